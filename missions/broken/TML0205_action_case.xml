<!-- expect: TML0205 "Take_Off" -->
<mission name="Courtyard hop">
  <task name="Take off">
    <action name="Take_Off"/>
  </task>
  <task name="Cross the courtyard">
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="6"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
