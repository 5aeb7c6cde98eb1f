<!-- expect: TML0601 "item position" -->
<mission name="Collect the item">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Search">
    <skill name="RECOGNIZE_ITEMS"/>
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Go to the item">
    <action name="GO_TO_POINT">
      <argument name="coordinates" label="item position"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Item seen">
      <condition currentTask="Search"/>
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="item position"/>
      </action>
      <termination mode="NEXT_TASK"/>
    </event>
  </event_handling>
</mission>
