<!-- expect: TML0104 "task" -->
<mission name="Inspection">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Inspect the wall">
    <skill name="AVOID_OBSTACLES">
      <task name="Approach">
        <action name="GO_TO_POINT">
          <argument name="coordinates" value="(2.0, 3.0, 1.5)"/>
        </action>
      </task>
    </skill>
    <action name="WAIT">
      <argument name="duration" value="5"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
