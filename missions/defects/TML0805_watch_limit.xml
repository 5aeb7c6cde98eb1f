<!-- expect: TML0805 "Battery low" -->
<!-- limits: max_event_watch = 5 -->
<!--
  Two events that watch every task: 2 x 3 pairs, past the lowered limit of 5 (the default is
  2^24). The graph checks are skipped and say so, on the event that watches the most tasks (the
  first of the widest).
-->
<mission name="Watched everywhere">
  <task name="Take off"><action name="TAKE_OFF"/></task>
  <task name="Hold"><action name="WAIT"><argument name="duration" value="5"/></action></task>
  <task name="Land"><action name="LAND"/></task>
  <event_handling>
    <event name="Battery low">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
    <event name="Battery very low">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="10"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
