<!-- expect: TML0001 "1.5" -->
<mission name="Hallway inspection">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly down the hallway">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value=1.5/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
