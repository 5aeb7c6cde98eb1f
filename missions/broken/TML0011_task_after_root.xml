<!-- expect: TML0011 "task" -->
<mission name="Parcel drop">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Drop the parcel">
    <action name="DROP_ITEM"/>
  </task>
</mission>
<task name="Land">
  <action name="LAND"/>
</task>
