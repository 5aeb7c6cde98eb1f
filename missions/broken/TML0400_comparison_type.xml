<!-- expect: TML0400 "greater than" -->
<mission name="Colour gate">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Pass the gate">
    <action name="GO_TO_RECTANGLE">
      <argument name="frame color" value="green"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Red light">
      <condition parameter="observed_color" comparison="greater than" value="red"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
