<!-- expect: TML0114 "condition" -->
<mission name="Careful landing">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Reach the pad">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(4, 4, 1)"/>
    </action>
  </task>
  <task name="Extra loop">
    <action name="ROTATE_YAW">
      <argument name="rotation angle" value="360"/>
    </action>
    <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="50"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
