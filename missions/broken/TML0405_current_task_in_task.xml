<!-- expect: TML0405 "currentTask" -->
<mission name="Inspection round">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Inspect the mast">
    <action name="MOVE">
      <argument name="direction" value="up"/>
      <argument name="distance" value="10"/>
    </action>
  </task>
  <task name="Take the photo">
    <condition currentTask="Inspect the mast"/>
    <action name="WAIT">
      <argument name="duration" value="3"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
