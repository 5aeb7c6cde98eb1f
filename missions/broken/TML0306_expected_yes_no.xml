<!-- expect: TML0306 "maybe" -->
<mission name="Cave mapping">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Explore the cave">
    <action name="EXPLORE_SPACE">
      <argument name="build map" value="maybe"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
