<!-- A first-release (D0) mission using every D0 form the built-in profile and the language know;
     `tmlc --fix` migrates it to D1 (docs/language.md, section 14) without changing its meaning. -->
<mission name="Hangar inspection">
  <behavior name="avoidingObstacles"/>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Remember the gate">
    <action name="REMEMBER_POINT">
      <argument name="point_name" value="gate"/>
    </action>
  </task>
  <task name="Look around">
    <behavior name="recognizingArucoMarkers"></behavior>
    <behavior name="Self_Locate_By_Markers"/>
    <task name="Hold">
      <action name="HOVER">
        <argument name="duration" value="2"/>
      </action>
    </task>
    <task name="Step aside">
      <action name="MOVE">
        <argument name="point" value="(1, 0, 0)"/>
      </action>
    </task>
    <task name="Flip forwards">
      <action name="FLIP_FRONT"/>
    </task>
    <task name="Flip back">
      <action name="FLIP_BACK">
      </action>
    </task>
    <task name="Flip left">
      <action name="flip_left"/>
    </task>
  </task>
  <task name="Back to the gate">
    <skill name="selfLocalizingByArucoMarkers"/>
    <skill name="detectingObstaclesByArucoMarkers"/>
    <behavior name="recognizingVisualMarkers"/>
    <behavior name="selfLocalizingByMarkers"/>
    <action name="GO_TO_POINT">
      <argument name="point_name" value="gate"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Marker seen">
      <condition parameter="ArucoVisualMarker" comparison="equal" value="3"/>
      <action name="FLIP_RIGHT"/>
      <ending step="REPEAT_TASK"/>
    </event>
    <event name="Low battery">
      <condition parameter="percentageBatteryCharge" comparison="less" value="15"/>
      <action name="LAND"/>
      <ending step="abort_mission"></ending>
    </event>
  </event_handling>
</mission>
