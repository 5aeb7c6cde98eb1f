<!-- expect: TML0005 "&nbsp;" -->
<mission name="Garden&nbsp;patrol">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Cross the garden">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="8"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
