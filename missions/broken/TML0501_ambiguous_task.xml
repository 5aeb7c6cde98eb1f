<!-- expect: TML0501 "Stabilize" -->
<mission name="Two stops">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="First stop">
    <task name="Go there">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(5, 0, 2)"/>
      </action>
    </task>
    <task name="Stabilize">
      <action name="STABILIZE"/>
    </task>
  </task>
  <task name="Second stop">
    <task name="Go there">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(5, 5, 2)"/>
      </action>
    </task>
    <task name="Stabilize">
      <action name="STABILIZE"/>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Gust while holding">
      <condition currentTask="Stabilize"/>
      <condition parameter="action confirmation" comparison="equal" value="failure"/>
      <termination mode="REPEAT_TASK"/>
    </event>
  </event_handling>
</mission>
