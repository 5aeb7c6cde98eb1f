<!-- expect: TML0803 "TAKE_OFF" -->
<!-- The mission ends after the photo run, with the vehicle still in the air. -->
<mission name="Photo run">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly the run">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(10, 0, 5)"/></action>
  </task>
  <task name="Turn">
    <action name="ROTATE_YAW"><argument name="angle" value="180"/></action>
  </task>
</mission>
