<!-- expect: TML0804 "MOVE_FORWARDS" -->
<!-- The vehicle lands to be unloaded, then is asked to fly on without taking off again. -->
<mission name="Parcel">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly to the drop zone">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(8, 2, 2)"/></action>
  </task>
  <task name="Land to drop">
    <action name="LAND"/>
  </task>
  <task name="Unload">
    <action name="WAIT"><argument name="duration" value="15"/></action>
  </task>
  <task name="Fly on">
    <action name="MOVE_FORWARDS"><argument name="distance" value="3"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
