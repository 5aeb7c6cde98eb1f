<!-- expect: TML0600 "exit" -->
<mission name="Leave the hall">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Explore the hall">
    <action name="EXPLORE_SPACE"/>
  </task>
  <task name="Leave through the exit">
    <condition label="exit" comparison="known" value="yes"/>
    <action name="MOVE_FORWARDS">
      <argument name="distance" value="4"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
