<!-- expect: TML0801 "Survey" -->
<!-- expect: TML0800 "observed_color" comparison="not equal to" value="red" -->
<!-- The event watches "Survey", which never runs (its conditions clash), so the event never fires. -->
<mission name="Survey">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Survey">
    <condition parameter="observed_color" comparison="equal" value="red"/>
    <condition parameter="observed_color" comparison="not equal to" value="red"/>
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Red seen while surveying">
      <condition currentTask="Survey"/>
      <condition parameter="observed_color" comparison="equal" value="green"/>
      <action name="FLIP"/>
      <termination mode="CONTINUE"/>
    </event>
  </event_handling>
</mission>
