<!-- expect: TML0300 "speed" -->
<mission name="Tunnel run">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly through the tunnel">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="30"/>
      <argument name="speed" value="2"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
