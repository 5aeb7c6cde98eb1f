<!-- expect: TML0110 "event_handling" -->
<mission name="Guarded survey">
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
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="15"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
  <event_handling>
    <event name="Action failed">
      <condition parameter="ACTION_FAILURE" comparison="equal" value="timeout"/>
      <termination mode="NEXT_TASK"/>
    </event>
  </event_handling>
</mission>
