<!-- expect: TML0100 "task" -->
<task name="Photograph the chimney">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Climb to the chimney">
    <action name="MOVE">
      <argument name="direction" value="up"/>
      <argument name="distance" value="6"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</task>
