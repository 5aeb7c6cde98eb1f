<!-- expect: TML0601 "landing spot" -->
<mission name="Return to the landing spot">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Check the landing spot">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="landing spot"/>
    </action>
  </task>
  <task name="Fly out">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="5"/>
    </action>
  </task>
  <task name="Memorize the landing spot">
    <action name="MEMORIZE_POINT">
      <argument name="coordinates" label="landing spot"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
