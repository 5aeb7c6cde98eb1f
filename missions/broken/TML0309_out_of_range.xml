<!-- expect: TML0309 "450" -->
<mission name="Panorama">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Turn for the panorama">
    <action name="ROTATE_YAW">
      <argument name="rotation angle" value="450"/>
    </action>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
