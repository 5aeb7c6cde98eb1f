<!--
  The IMAV 2016 indoor competition mission of the TML paper's Appendix A, corrected.

  The paper's listing has slips that tmlc reports: arguments after self-closed actions,
  label="yes" and label="90" where value= is meant. This is the mission as its authors meant it.
-->
<mission name="Indoor Competition IMAV 2016">
  <skill name="AVOID_OBSTACLES"/>
  <task name="Take off at operating zone">
    <skill name="SELF_LOCATE_BY_MARKERS"/>
    <task name="Take off to start the mission">
      <action name="TAKE_OFF"/>
    </task>
    <task name="Memorize operating zone">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="operating zone"/>
      </action>
    </task>
  </task>
  <task name="Enter building">
    <task name="Go to the door">
      <action name="GO_TO_RECTANGLE">
        <argument name="frame color" value="red"/>
      </action>
    </task>
    <task name="Enter through the door">
      <action name="MOVE_FORWARDS">
        <argument name="distance" value="1.5"/>
      </action>
    </task>
    <task name="Memorize where is the door">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="door coordinates"/>
      </action>
    </task>
  </task>
  <task name="Explore building">
    <skill name="RECOGNIZE_ITEMS"/>
    <skill name="RECOGNIZE_BUCKETS"/>
    <action name="EXPLORE_SPACE">
      <argument name="build map" value="yes"/>
    </action>
  </task>
  <task name="Transport item A">
    <condition label="item A coordinates" comparison="known" value="yes"/>
    <condition label="bucket A coordinates" comparison="known" value="yes"/>
    <task name="Go to item A">
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="item A coordinates"/>
      </action>
    </task>
    <task name="Pick up item A">
      <action name="PICK_UP_ITEM"/>
    </task>
    <task name="Go to bucket A">
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="bucket A coordinates"/>
      </action>
    </task>
    <task name="Drop item A">
      <action name="DROP_ITEM"/>
    </task>
  </task>
  <task name="Exit building">
    <task name="Return to the door">
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="door coordinates"/>
      </action>
    </task>
    <task name="Correct orientation">
      <action name="ROTATE_YAW">
        <argument name="angle" value="90"/>
      </action>
    </task>
    <task name="Exit building through the door">
      <action name="MOVE_FORWARDS">
        <argument name="distance" value="1.5"/>
      </action>
    </task>
  </task>
  <task name="Land at operating zone">
    <skill name="SELF_LOCATE_BY_MARKERS"/>
    <task name="Go to operating zone">
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="operating zone"/>
      </action>
    </task>
    <task name="Final landing">
      <action name="LAND"/>
    </task>
  </task>
  <event_handling>
    <event name="Item A found">
      <condition currentTask="Explore building"/>
      <condition parameter="Item A found" comparison="equal" value="yes"/>
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="item A coordinates"/>
      </action>
      <termination mode="CONTINUE"/>
    </event>
    <event name="Bucket A found">
      <condition currentTask="Explore building"/>
      <condition parameter="Bucket A found" comparison="equal" value="yes"/>
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="bucket A coordinates"/>
      </action>
      <termination mode="CONTINUE"/>
    </event>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="15"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
