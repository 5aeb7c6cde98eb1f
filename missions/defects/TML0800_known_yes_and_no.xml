<!-- expect: TML0800 "home" -->
<!-- "home" cannot be both known and unknown: the return never runs. -->
<mission name="Known and unknown">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Remember home">
    <action name="MEMORIZE_POINT"><argument name="coordinates" label="home"/></action>
  </task>
  <task name="Go out">
    <action name="MOVE"><argument name="direction" value="forward"/><argument name="distance" value="4"/></action>
  </task>
  <task name="Return">
    <condition label="home" comparison="known" value="yes"/>
    <condition label="home" comparison="known" value="no"/>
    <action name="GO_TO_POINT"><argument name="coordinates" label="home"/></action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
