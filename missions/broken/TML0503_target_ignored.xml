<!-- expect: TML0503 "task" -->
<mission name="Boundary patrol">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Patrol">
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Return home">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(0, 0, 2)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="25"/>
      <termination mode="NEXT_TASK" task="Return home"/>
    </event>
  </event_handling>
</mission>
