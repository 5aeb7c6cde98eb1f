<!-- expect: TML0004 "<!DOCTYPE" -->
<!DOCTYPE mission [
  <!ENTITY home "(0, 0, 1.5)">
]>
<mission name="Return home">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Go home">
    <action name="GO_TO_POINT">
      <argument name="coordinates" value="(0, 0, 1.5)"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
