<!-- expect: TML0410 "0" -->
<mission name="Laps">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Lap">
    <repeat times="0"/>
    <action name="ROTATE_YAW">
      <argument name="rotation angle" value="360"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
