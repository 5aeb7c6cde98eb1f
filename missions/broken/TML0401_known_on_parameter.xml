<!-- expect: TML0401 "known" -->
<mission name="Fetch the sample">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Search for the sample">
    <skill name="RECOGNIZE_ITEMS"/>
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Fetch it">
    <condition parameter="sample position" comparison="known" value="yes"/>
    <task name="Go to the sample">
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="sample position"/>
      </action>
    </task>
    <task name="Pick it up">
      <action name="PICK_UP_ITEM"/>
    </task>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
  <event_handling>
    <event name="Sample seen">
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="sample position"/>
      </action>
      <termination mode="CONTINUE"/>
    </event>
  </event_handling>
</mission>
