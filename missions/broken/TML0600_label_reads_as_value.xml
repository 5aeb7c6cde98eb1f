<!-- expect: TML0600 "90" -->
<mission name="Face the exit">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Correct orientation">
    <action name="ROTATE_YAW">
      <argument name="angle" label="90"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
