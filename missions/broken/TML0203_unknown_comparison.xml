<!-- expect: TML0203 "lower than" -->
<mission name="Long survey">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Survey">
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="lower than" value="20"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
