<!-- expect: TML0301 "WAIT" -->
<mission name="Wind test">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Hold against the wind">
    <action name="WAIT"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
