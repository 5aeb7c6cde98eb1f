<!-- expect: TML0302 "time" -->
<mission name="Wind test">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Hold against the wind">
    <action name="WAIT">
      <argument name="duration" value="20"/>
      <argument name="time" value="30"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
