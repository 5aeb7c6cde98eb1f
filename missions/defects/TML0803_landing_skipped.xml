<!-- expect: TML0803 "TAKE_OFF" -->
<!-- The landing has a condition: when the battery is above 50 % it is skipped and the mission ends in the air. -->
<mission name="Conditional landing">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Patrol">
    <action name="MOVE"><argument name="direction" value="forward"/><argument name="distance" value="6"/></action>
  </task>
  <task name="Land">
    <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="50"/>
    <action name="LAND"/>
  </task>
</mission>
