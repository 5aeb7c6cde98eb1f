<!-- expect: TML1004 "GO_TO_POINT" line 10 -->
<!-- Above the pole's top, but planned from 0.7 m, where the pole stands in the way. -->
<mission name="On top of the pole">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Look down">
    <skill name="AVOID_OBSTACLES"/>
    <task name="Over the pole">
      <action name="GO_TO_POINT"><argument name="coordinates" value="(5.0, 3.8, 1.9)"/></action>
    </task>
    <task name="Back">
      <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 4.0, 1.9)"/></action>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
