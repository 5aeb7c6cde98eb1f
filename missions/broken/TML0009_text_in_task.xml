<!-- expect: TML0009 "first climb to take-off altitude" -->
<mission name="Roof check">
  <task name="Take off">
    first climb to take-off altitude
    <action name="TAKE_OFF"/>
  </task>
  <task name="Look at the roof">
    <action name="ROTATE_YAW">
      <argument name="orientation angle" value="180"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
