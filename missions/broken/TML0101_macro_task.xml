<!-- expect: TML0101 "macro_task" -->
<mission name="Deliver two parcels">
  <macro_task name="Deliver">
    <task name="Go to the drop zone">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(12, 4, 2)"/>
      </action>
    </task>
    <task name="Drop the parcel">
      <action name="DROP_ITEM"/>
    </task>
  </macro_task>
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
