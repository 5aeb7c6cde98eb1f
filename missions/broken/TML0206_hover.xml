<!-- expect: TML0206 "HOVER" -->
<mission name="Photo stop">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Hold for the photo">
    <action name="HOVER">
      <argument name="duration" value="8"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
