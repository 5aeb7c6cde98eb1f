<!-- expect: TML0112 "Low battery" -->
<mission name="Field survey">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Survey">
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="15"/>
      <action name="LAND"/>
    </event>
  </event_handling>
</mission>
