<!-- expect: TML0108 "Scan the shelves" -->
<mission name="Stock count">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Scan the shelves">
    <skill name="RECOGNIZE_ITEMS"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
