<!-- expect: TML0013 "tsak" -->
<mission name="Bridge inspection">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </tsak>
  <task name="Hover under the bridge">
    <action name="WAIT">
      <argument name="duration" value="20"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
