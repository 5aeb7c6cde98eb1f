<!-- expect: TML0602 "start" -->
<mission name="Survey and land">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Memorize the start">
    <action name="MEMORIZE_POINT">
      <argument name="coordinates" label="start"/>
    </action>
  </task>
  <task name="Survey">
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
