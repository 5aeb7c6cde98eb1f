<!-- expect: TML0204 "STOP_MISSION" -->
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
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
      <action name="LAND"/>
      <termination mode="STOP_MISSION"/>
    </event>
  </event_handling>
</mission>
