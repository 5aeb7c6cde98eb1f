<!-- expect: TML1005 "GO_TO_POINT" line 8 -->
<!-- The section 5.1 square's first leg without AVOID_OBSTACLES: 0.1 m from the pole. -->
<mission name="Straight past the pole">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Corner A">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(6.0, 4.0, 1.0)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
