<!-- expect: TML0803 "END_MISSION" -->
<!-- When the subject is found the mission ends at once, without landing. -->
<mission name="Search">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Search">
    <skill name="RECOGNIZE_ARUCO_MARKERS"/>
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Subject found">
      <condition currentTask="Search"/>
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="includes" value="1"/>
      <action name="FLIP"/>
      <termination mode="END_MISSION"/>
    </event>
  </event_handling>
</mission>
