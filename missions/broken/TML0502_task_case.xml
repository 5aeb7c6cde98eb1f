<!-- expect: TML0502 "explore building" -->
<mission name="Building search">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Explore building">
    <skill name="RECOGNIZE_ITEMS"/>
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Item found">
      <condition currentTask="explore building"/>
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <termination mode="NEXT_TASK"/>
    </event>
  </event_handling>
</mission>
