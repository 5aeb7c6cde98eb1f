<!-- expect: TML1002 "GO_TO_POINT" line 9 -->
<!-- vehicle: action_timeout = 5 -->
<!-- With a 5 s action timeout (a profile's), an 8 m leg cannot arrive in time. -->
<mission name="In a hurry">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Across">
    <action name="GO_TO_POINT"><argument name="coordinates" value="(4.0, 12.0, 1.0)"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
