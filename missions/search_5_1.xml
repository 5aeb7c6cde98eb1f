<!--
  The surveillance mission of the TML paper's section 5.1, written for tml.

  Starting at (4, 4), the vehicle flies a square of side 2 m, avoiding obstacles, and looks
  for the searched subject, which carries ArUco marker 1. When it sees the subject it raises
  an alert (a flip) and returns to where it started, and lands there.
-->
<mission name="Search for a subject (section 5.1)">
  <task name="Preparation">
    <task name="Take off">
      <action name="TAKE_OFF"/>
    </task>
    <task name="Stabilize after take-off">
      <action name="STABILIZE"/>
    </task>
    <task name="Memorize the starting point">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="start"/>
      </action>
    </task>
  </task>

  <task name="Search the square">
    <skill name="AVOID_OBSTACLES"/>
    <skill name="RECOGNIZE_ARUCO_MARKERS"/>
    <task name="Go to corner A">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(6.0, 4.0, 1.0)"/>
      </action>
    </task>
    <task name="Go to corner B">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(6.0, 6.0, 1.0)"/>
      </action>
    </task>
    <task name="Go to corner C">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(4.0, 6.0, 1.0)"/>
      </action>
    </task>
    <task name="Back to corner D">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(4.0, 4.0, 1.0)"/>
      </action>
    </task>
  </task>

  <task name="Finish">
    <task name="Stabilize before landing">
      <action name="STABILIZE"/>
    </task>
    <task name="Land">
      <action name="LAND"/>
    </task>
  </task>

  <event_handling>
    <event name="Subject found">
      <condition currentTask="Search the square"/>
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="1"/>
      <action name="STABILIZE"/>
      <action name="FLIP">
        <argument name="direction" value="front"/>
      </action>
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="start"/>
      </action>
      <action name="LAND"/>
      <termination mode="END_MISSION"/>
    </event>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
