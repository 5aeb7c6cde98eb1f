<!-- A mission saved as Latin-1 instead of UTF-8. -->
<mission name="Café terrace">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
