<!-- expect: TML0116 "argument" -->
<mission name="Corridor">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly the corridor">
    <argument name="distance" value="12"/>
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="12"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
