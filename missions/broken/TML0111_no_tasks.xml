<!-- expect: TML0111 "mission" -->
<mission name="Obstacle course">
  <skill name="AVOID_OBSTACLES"/>
  <event_handling>
    <event name="Low battery">
      <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="15"/>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
