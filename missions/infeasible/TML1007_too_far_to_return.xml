<!-- expect: TML1007 "WAIT" line 11 -->
<!-- A long watch in the far corner: landing there is still possible, flying home is not. -->
<mission name="Watch from the corner">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="To the corner">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(8.5, 12.5, 1.0)"/></action>
  </task>
  <task name="Watch">
    <action name="WAIT"><argument name="duration" value="2940"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
