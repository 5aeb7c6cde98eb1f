<!-- expect: TML0307 "argument" -->
<mission name="Wind test">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Hold against the wind">
    <action name="WAIT">
      <argument name="duration"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
