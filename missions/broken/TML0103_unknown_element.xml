<!-- expect: TML0103 "speed" -->
<mission name="Hallway inspection">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly down the hallway">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="15"/>
      <speed value="0.5"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
