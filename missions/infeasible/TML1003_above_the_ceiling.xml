<!-- expect: TML1003 "GO_TO_POINT" line 8 -->
<!-- 2.9 m up in a 3 m room: the body's top would be at 3.2 m. -->
<mission name="Up to the ceiling">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Climb">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 4.0, 2.9)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
