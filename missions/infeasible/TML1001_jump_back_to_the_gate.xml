<!-- expect: TML1001 "GO_TO_POINT" line 9 -->
<!-- vehicle: reserve = 97.55 -->
<!-- A 97.55 % reserve leaves 2.45 % to fly on: enough for the gate and back, then the hangar; not for the gate again when the alarm sends the vehicle there (only the path after the handler). -->
<mission name="Back to the gate">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Inspect the gate">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(8.0, 12.0, 1.0)"/></action>
  </task>
  <task name="Back to the hangar">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 4.0, 1.0)"/></action>
  </task>
  <task name="Watch the hangar">
    <skill name="RECOGNIZE_ARUCO_MARKERS"/>
    <action name="WAIT"><argument name="duration" value="5"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Alarm at the gate">
      <condition currentTask="Watch the hangar"/>
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="2"/>
      <action name="STABILIZE"/>
      <termination mode="JUMP_TO_TASK" task="Inspect the gate"/>
    </event>
  </event_handling>
</mission>
