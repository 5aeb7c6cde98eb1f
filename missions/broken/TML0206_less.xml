<!-- expect: TML0206 "less" -->
<mission name="Cluttered room">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Cross the room">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(5, 3, 1.2)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less" value="15"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
