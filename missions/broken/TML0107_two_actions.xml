<!-- expect: TML0107 "action" -->
<mission name="Pick and climb">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Pick up the sample">
    <action name="PICK_UP_ITEM"/>
    <action name="MOVE">
      <argument name="direction" value="up"/>
      <argument name="distance" value="2"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
