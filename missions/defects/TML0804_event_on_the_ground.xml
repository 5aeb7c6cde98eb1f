<!-- expect: TML0804 "STABILIZE" -->
<!-- The low-battery event watches the whole mission, including the wait on the ground before take-off. -->
<mission name="Preflight wait">
  <task name="Wait for clearance">
    <action name="WAIT"><argument name="duration" value="20"/></action>
  </task>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(4, 4, 2)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
      <action name="STABILIZE"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
