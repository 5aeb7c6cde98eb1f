<!-- expect: TML0305 "sideways" -->
<mission name="Shelf scan">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Slide along the shelf">
    <action name="MOVE">
      <argument name="direction" value="sideways"/>
      <argument name="distance" value="3"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
