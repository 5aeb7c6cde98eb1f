<!-- expect: TML0206 "behavior" -->
<mission name="Cluttered room">
  <behavior name="avoidingObstacles"/>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Cross the room">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(5, 3, 1.2)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
