<!-- expect: TML0113 "<argument name="distance" value="1.5"/>" -->
<mission name="Through the door">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Enter through the door">
    <action name="MOVE_FORWARDS"/>
    <argument name="distance" value="1.5"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
