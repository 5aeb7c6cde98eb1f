<!-- expect: TML0801 "Item A found" comparison="equal" value="yes" -->
<!-- "Item A found" has a value only while RECOGNIZE_ITEMS is on, and no task the event watches switches it on. -->
<mission name="Find the item">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Explore">
    <skill name="AVOID_OBSTACLES"/>
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Item found">
      <condition currentTask="Explore"/>
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <action name="STABILIZE"/>
      <action name="PICK_UP_ITEM"/>
      <termination mode="CONTINUE"/>
    </event>
  </event_handling>
</mission>
