<!-- expect: TML0205 "abort_mission" -->
<mission name="Courtyard hop">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Cross the courtyard">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="6"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="10"/>
      <action name="LAND"/>
      <termination mode="abort_mission"/>
    </event>
  </event_handling>
</mission>
