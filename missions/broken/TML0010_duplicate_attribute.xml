<!-- expect: TML0010 "value" -->
<mission name="Short hop">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Hop forwards">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="2" value="3"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
