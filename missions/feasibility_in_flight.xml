<!--
  The feasibility checks in flight (docs/simulator.md, "Feasibility in flight"), with
  missions/worlds/obstacle_appears.toml.

  The vehicle patrols three straight legs from its start at (4, 4), without AVOID_OBSTACLES. While
  it flies the first, a crate appears across the second. Before the second leg starts, the
  simulator checks it from the state it is in and the obstacles present now: the straight leg
  would pass through the crate, so it is refused and fails with the reason `infeasible`. The
  handler "Leg refused" takes over: the vehicle flies back to where it took off, lands, and the
  mission aborts.
-->
<mission name="Patrol with a refused leg">
  <task name="Preparation">
    <task name="Take off">
      <action name="TAKE_OFF"/>
    </task>
    <task name="Stabilize after take-off">
      <action name="STABILIZE"/>
    </task>
    <task name="Memorize the start">
      <action name="MEMORIZE_POINT">
        <argument name="coordinates" label="start"/>
      </action>
    </task>
  </task>

  <task name="Patrol">
    <task name="Leg 1, north">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(4.0, 6.0, 1.0)"/>
      </action>
    </task>
    <task name="Leg 2, east">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(7.0, 6.0, 1.0)"/>
      </action>
    </task>
    <task name="Leg 3, north">
      <action name="GO_TO_POINT">
        <argument name="coordinates" value="(7.0, 9.0, 1.0)"/>
      </action>
    </task>
  </task>

  <task name="Land">
    <action name="LAND"/>
  </task>

  <event_handling>
    <event name="Leg refused">
      <condition parameter="ACTION_FAILURE" comparison="equal" value="infeasible"/>
      <action name="STABILIZE"/>
      <action name="GO_TO_POINT">
        <argument name="coordinates" label="start"/>
      </action>
      <action name="LAND"/>
      <termination mode="ABORT_MISSION"/>
    </event>
  </event_handling>
</mission>
