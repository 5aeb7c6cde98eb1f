<!-- expect: TML0801 "action confirmation" comparison="equal" value="failure" -->
<!-- An action ends either in success or in failure, never both. -->
<mission name="Outcomes">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Pick up">
    <action name="PICK_UP_ITEM"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Pick-up unclear">
      <condition currentTask="Pick up"/>
      <condition parameter="action confirmation" comparison="equal" value="success"/>
      <condition parameter="action confirmation" comparison="equal" value="failure"/>
      <termination mode="REPEAT_TASK"/>
    </event>
  </event_handling>
</mission>
