<!-- expect: TML0303 "two" -->
<mission name="Tunnel run">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly through the tunnel">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="two"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
