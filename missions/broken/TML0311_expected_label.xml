<!-- expect: TML0311 "value" -->
<mission name="Return to base">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Remember the base">
    <action name="MEMORIZE_POINT">
      <argument name="coordinates" value="base"/>
    </action>
  </task>
  <task name="Fly out">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="10"/>
    </action>
  </task>
  <task name="Back to base">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="base"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
