<!-- A first-release (D0) patrol written with tabs and CRLF line ends, as Windows editors kept
     them, with the Appendix A slip of arguments after a self-closed action: `tmlc --fix` keeps
     both in what it writes. -->
<mission name="Warehouse patrol">
	<task name="Take off">
		<action name="TAKE_OFF"/>
	</task>
	<task name="Mark the dock">
		<action name="REMEMBER_POINT"/>
		<argument name="point_name" value="dock"/>
	</task>
	<task name="Patrol">
		<behavior name="avoidingObstacles">
		</behavior>
		<repeat times="2"/>
		<task name="Aisle">
			<action name="MOVE">
				<argument name="point" value="(4, 0, 0)"/>
			</action>
		</task>
		<task name="Pause">
			<action name="HOVER"/>
			<argument name="duration" value="1"/>
		</task>
	</task>
	<task name="Home">
		<action name="GO_TO_POINT">
			<argument name="point_name" value="dock"/>
		</action>
	</task>
	<task name="Salute">
		<action name="FLIP_FRONT"/>
	</task>
	<task name="Land">
		<action name="LAND"/>
	</task>
	<event_handling>
		<event name="Battery low">
			<condition parameter="percentageBatteryCharge" comparison="LESS" value="25"/>
			<action name="LAND"/>
			<ending step="ABORT_MISSION"/>
		</event>
	</event_handling>
</mission>
