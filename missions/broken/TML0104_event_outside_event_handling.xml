<!-- expect: TML0104 "event" -->
<mission name="Perimeter flight">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly the perimeter">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(20, 0, 3)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event name="Low battery">
    <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
    <action name="LAND"/>
    <termination mode="ABORT_MISSION"/>
  </event>
</mission>
