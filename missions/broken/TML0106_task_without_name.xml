<!-- expect: TML0106 "task" -->
<mission name="Quick look">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task>
    <action name="ROTATE_YAW">
      <argument name="rotation angle" value="360"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
