<!-- expect: TML0103 "actoin" -->
<mission name="Orchard row">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Fly along the row">
    <actoin name="MOVE_FORWARDS">
      <argument name="distance" value="25"/>
    </actoin>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
