<!-- expect: TML0110 "repeat" -->
<mission name="Square pattern">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Side of the square">
    <repeat times="4"/>
    <repeat times="2"/>
    <task name="Fly a side">
      <action name="MOVE_FORWARDS">
        <argument name="distance" value="3"/>
      </action>
    </task>
    <task name="Turn the corner">
      <action name="ROTATE_YAW">
        <argument name="rotation angle" value="90"/>
      </action>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
