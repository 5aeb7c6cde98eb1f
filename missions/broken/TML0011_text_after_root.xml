<!-- expect: TML0011 "end of mission" -->
<mission name="Parcel drop">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Drop the parcel">
    <action name="DROP_ITEM"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
end of mission
