<!-- expect: TML0308 "label" -->
<mission name="Return to base">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Remember the base">
    <action name="MEMORIZE_POINT">
      <argument name="coordinates" label="base"/>
    </action>
  </task>
  <task name="Fly out">
    <action name="MOVE">
      <argument name="coordinates" label="base"/>
    </action>
  </task>
  <task name="Fly back to the base">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="base"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
