<!-- expect: TML0301 "GO_TO_POINT" -->
<mission name="Dock approach">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Go to the dock">
    <action name="GO_TO_POINT"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
