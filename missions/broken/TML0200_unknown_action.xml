<!-- expect: TML0200 "TAKEOFF" -->
<mission name="Morning flight">
  <task name="Take off">
    <action name="TAKEOFF"/>
  </task>
  <task name="Hover">
    <action name="WAIT">
      <argument name="duration" value="30"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
