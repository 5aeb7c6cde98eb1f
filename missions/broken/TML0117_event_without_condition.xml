<!-- expect: TML0117 "Emergency landing" -->
<mission name="Lake crossing">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Cross the lake">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(60, 0, 4)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Emergency landing">
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
