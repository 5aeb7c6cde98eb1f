<!-- expect: TML0008 "" -->
<!--
  Patrol mission, to be written once the floor plan is known.
  <mission name="Night patrol"> ... </mission>
-->
