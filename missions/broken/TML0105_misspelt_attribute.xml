<!-- expect: TML0105 "time" -->
<mission name="Three laps">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Lap">
    <repeat time="3"/>
    <action name="MOVE">
      <argument name="coordinates" value="(0, 5, 0)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
