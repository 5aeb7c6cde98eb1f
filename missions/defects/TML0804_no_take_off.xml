<!-- expect: TML0804 "STABILIZE" -->
<!-- The mission forgets to take off: the first action that needs the air is reported, once. -->
<mission name="Forgot to take off">
  <task name="Steady">
    <action name="STABILIZE"/>
  </task>
  <task name="Fly">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(1, 1, 1)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
