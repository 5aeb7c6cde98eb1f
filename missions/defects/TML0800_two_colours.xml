<!-- expect: TML0800 "observed_color" comparison="equal" value="blue" -->
<!-- One colour cannot be red and blue at once: the gate task never runs, and nor do its subtasks. -->
<mission name="Gates">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Through the gate">
    <condition parameter="observed_color" comparison="equal" value="red"/>
    <condition parameter="observed_color" comparison="equal" value="blue"/>
    <task name="Approach">
      <action name="GO_TO_RECTANGLE"><argument name="frame color" value="red"/></action>
    </task>
    <task name="Cross">
      <action name="MOVE_FORWARDS"><argument name="distance" value="2"/></action>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
