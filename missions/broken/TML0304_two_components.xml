<!-- expect: TML0304 "(4.0, 2.5)" -->
<mission name="Balcony visit">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Go to the balcony">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(4.0, 2.5)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
