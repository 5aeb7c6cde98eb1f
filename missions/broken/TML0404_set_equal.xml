<!-- expect: TML0404 "equal" -->
<mission name="Marker hunt">
  <skill name="RECOGNIZE_ARUCO_MARKERS"/>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Search for marker 7">
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Marker 7 seen">
      <condition parameter="RECOGNIZED_ARUCO_MARKERS" comparison="equal" value="7"/>
      <termination mode="NEXT_TASK"/>
    </event>
  </event_handling>
</mission>
