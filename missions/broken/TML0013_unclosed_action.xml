<!-- expect: TML0013 "task" -->
<mission name="Shelf count">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Face the shelf">
    <action name="ROTATE_YAW">
      <argument name="orientation angle" value="90"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
