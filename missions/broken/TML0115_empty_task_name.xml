<!-- expect: TML0115 "name=""" -->
<mission name="Test flight">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="">
    <action name="WAIT">
      <argument name="duration" value="10"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
