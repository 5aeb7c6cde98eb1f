<!-- expect: TML0800 "BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="0" -->
<!-- The battery's charge is 0 to 100 %: "less than 0" never holds, the emergency landing never runs. -->
<mission name="Hover test">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Emergency landing">
    <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="0"/>
    <action name="LAND"/>
  </task>
  <task name="Hover">
    <action name="WAIT"><argument name="duration" value="10"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
