<!-- expect: TML0102 "root_task" -->
<mission name="Search the field" root_task="Search">
  <task name="Search">
    <task name="Take off">
      <action name="TAKE_OFF"/>
    </task>
    <task name="Land">
      <action name="LAND"/>
    </task>
  </task>
</mission>
