<!-- expect: TML0802 "REPEAT_TASK" -->
<!-- Each time the marker is lost the hold starts again: nothing on the loop moves the vehicle. -->
<mission name="Hold over the marker">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Hold">
    <skill name="RECOGNIZE_VISUAL_MARKERS"/>
    <action name="WAIT"><argument name="duration" value="30"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Marker lost">
      <condition currentTask="Hold"/>
      <condition parameter="visualMarker" comparison="not equal to" value="7"/>
      <action name="STABILIZE"/>
      <termination mode="REPEAT_TASK"/>
    </event>
  </event_handling>
</mission>
