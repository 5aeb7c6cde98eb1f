<!-- expect: TML0801 "Go to B" -->
<!-- Only one task runs at a time: the event needs both "Go to A" and "Go to B" to be running. -->
<mission name="Two places">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Go to A">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(2, 0, 1)"/></action>
  </task>
  <task name="Go to B">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(0, 2, 1)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery on the way">
      <condition currentTask="Go to A"/>
      <condition currentTask="Go to B"/>
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="30"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
