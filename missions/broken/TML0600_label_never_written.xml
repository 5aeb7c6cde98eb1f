<!-- expect: TML0600 "charging pad" -->
<mission name="Recharge">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Inspect the tank">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(8, 3, 2)"/>
    </action>
  </task>
  <task name="Back to the charging pad">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="charging pad"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
