<!-- expect: TML0310 "relative coordinates" -->
<mission name="Dock approach">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Go to the dock">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(10, 2, 1)"/>
      <argument name="relative coordinates" value="(0, 0, -0.5)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
