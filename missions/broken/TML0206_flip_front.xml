<!-- expect: TML0206 "FLIP_FRONT" -->
<mission name="Show flight">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Flip">
    <action name="FLIP_FRONT"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
