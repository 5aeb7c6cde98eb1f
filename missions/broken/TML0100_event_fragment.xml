<!-- expect: TML0100 "event" -->
<event name="Low battery">
  <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="less than" value="15"/>
  <action name="LAND"/>
  <termination mode="ABORT_MISSION"/>
</event>
