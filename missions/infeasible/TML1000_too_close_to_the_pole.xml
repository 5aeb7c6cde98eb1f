<!-- expect: TML1000 "GO_TO_POINT" line 10 -->
<!-- A look at the pole from 0.05 m: the body keeps less than the 0.2 m clearance. -->
<mission name="Close look at the pole">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Inspect">
    <skill name="AVOID_OBSTACLES"/>
    <task name="Next to the pole">
      <action name="GO_TO_POINT"><argument name="coordinates" value="(5.0, 3.35, 1.0)"/></action>
    </task>
    <task name="Back">
      <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 4.0, 1.0)"/></action>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
