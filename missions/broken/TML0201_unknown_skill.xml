<!-- expect: TML0201 "AVOID_OBSTACLE" -->
<mission name="Forest path">
  <skill name="AVOID_OBSTACLE"/>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Follow the path">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="40"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
