<!-- expect: TML0802 "JUMP_TO_TASK" -->
<!-- Checking jumps back to waiting, and waiting leads to checking: the vehicle can spin here for ever. -->
<mission name="Operator">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Attend">
    <skill name="RECOGNIZE_OPERATOR_MESSAGES"/>
    <skill name="RECOGNIZE_VISUAL_MARKERS"/>
    <task name="Wait for the operator">
      <action name="WAIT"><argument name="duration" value="5"/></action>
    </task>
    <task name="Check the sign">
      <action name="STABILIZE"/>
    </task>
  </task>
  <task name="Go">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(3, 3, 1)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="No sign yet">
      <condition currentTask="Check the sign"/>
      <condition parameter="visualMarker" comparison="equal" value="0"/>
      <termination mode="JUMP_TO_TASK" task="Wait for the operator"/>
    </event>
  </event_handling>
</mission>
