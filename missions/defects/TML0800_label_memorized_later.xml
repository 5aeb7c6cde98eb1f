<!-- expect: TML0800 "door" -->
<!-- The return waits for "door", which is memorized only after it: the vehicle never returns to the door. -->
<mission name="Door">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Return to the door">
    <condition label="door" comparison="known" value="yes"/>
    <action name="GO_TO_POINT"><argument name="coordinates" label="door"/></action>
  </task>
  <task name="Find the door">
    <action name="GO_TO_RECTANGLE"><argument name="frame color" value="red"/></action>
  </task>
  <task name="Memorize the door">
    <action name="MEMORIZE_POINT"><argument name="coordinates" label="door"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
