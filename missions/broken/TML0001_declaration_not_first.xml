  <?xml version="1.0" encoding="UTF-8"?>
<!-- The XML declaration must be the first thing in the file: white space before it is not well-formed XML. -->
<mission name="Declared late">
  <task name="Take off">
    <action name="TAKE_OFF"/>
  </task>
  <task name="Land">
    <action name="LAND"/>
  </task>
</mission>
