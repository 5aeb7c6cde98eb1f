<!-- expect: TML1001 "GO_TO_POINT" line 10 -->
<!-- Eighty rounds of the room's length: about sixty fit in the battery. -->
<mission name="Endless patrol">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Patrol">
    <repeat times="80"/>
    <task name="North">
      <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 12.0, 1.0)"/></action>
    </task>
    <task name="South">
      <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 4.0, 1.0)"/></action>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
