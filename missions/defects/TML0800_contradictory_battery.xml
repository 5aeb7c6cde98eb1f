<!-- expect: TML0800 "BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="60" -->
<!-- A detour that needs the battery both below 40 % and above 60 %: it never flies. -->
<mission name="Inspect the tower">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Circle the tower">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(5, 0, 3)"/></action>
  </task>
  <task name="Extra pass">
    <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="40"/>
    <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="60"/>
    <action name="GO_TO_POINT"><argument name="coordinates" value="(0, 5, 3)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
