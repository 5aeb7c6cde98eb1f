<!-- expect: TML0109 "task" -->
<mission name="Window check">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Check the window">
    <action name="GO_TO_RECTANGLE">
      <argument name="frame color" value="blue"/>
    </action>
    <task name="Hold in front of it">
      <action name="WAIT">
        <argument name="duration" value="5"/>
      </action>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
