<!-- expect: TML0002 "" -->
<mission name="Warehouse survey">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Survey the aisles">
    <action name="EXPLORE_SPACE">
      <argument name="build map" value="yes"/>
    </action>
  </task>
  <task name="Land">
