<!--
  The surveillance mission of the TML paper's section 5.1 (missions/search_5_1.xml), written
  for the small quadcopter of quadcopter.toml: the same flight in its own vocabulary. The alert
  is a full turn, as the vehicle cannot flip.
-->
<mission name="Search for a subject (section 5.1, small quadcopter)">
  <task name="Preparation">
    <task name="Take off">
      <action name="ASCEND"/>
    </task>
    <task name="Settle after take-off">
      <action name="SETTLE"/>
    </task>
    <task name="Mark the starting point">
      <action name="MARK">
        <argument name="as" label="start"/>
      </action>
    </task>
  </task>

  <task name="Search the square">
    <skill name="AVOID_OBSTACLES"/>
    <skill name="RECOGNIZE_ARUCO_MARKERS"/>
    <task name="Go to corner A">
      <action name="FLY_TO">
        <argument name="target" value="(6.0, 4.0, 1.0)"/>
      </action>
    </task>
    <task name="Go to corner B">
      <action name="FLY_TO">
        <argument name="target" value="(6.0, 6.0, 1.0)"/>
      </action>
    </task>
    <task name="Go to corner C">
      <action name="FLY_TO">
        <argument name="target" value="(4.0, 6.0, 1.0)"/>
      </action>
    </task>
    <task name="Back to corner D">
      <action name="FLY_TO">
        <argument name="by" value="(0.0, -2.0, 0.0)"/>
      </action>
    </task>
  </task>

  <task name="Finish">
    <task name="Settle before landing">
      <action name="SETTLE"/>
    </task>
    <task name="Land">
      <action name="DESCEND"/>
    </task>
  </task>

  <event_handling>
    <event name="Subject found">
      <condition currentTask="Search the square"/>
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="1"/>
      <action name="SETTLE"/>
      <action name="SPIN">
        <argument name="by" value="360"/>
      </action>
      <action name="FLY_TO">
        <argument name="target" label="start"/>
      </action>
      <action name="DESCEND"/>
      <termination mode="END_MISSION"/>
    </event>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="20"/>
      <action name="DESCEND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
