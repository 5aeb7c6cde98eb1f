//! What a world file's optional `[vehicle]`, `[battery]` and `[sensors]` keys default to: an
//! AR.Drone 2.0 indoors, as Aerostack's own simulator modelled it (docs/world.md lists each).

use super::model::{BatterySpec, SensorSpec, VehicleSpec};

impl Default for VehicleSpec {
    fn default() -> Self {
        VehicleSpec {
            max_speed: 1.0,
            max_climb_rate: 0.5,
            max_descent_rate: 0.5,
            max_acceleration: 1.0,
            max_yaw_rate_deg: 90.0,
            takeoff_altitude: 0.7,
            takeoff_time: 3.0,
            landing_speed: 0.5,
            radius: 0.3,
            clearance: 0.2,
            grid_cell: 0.1,
            action_timeout: 120.0,
        }
    }
}

impl Default for BatterySpec {
    /// About 2 % a minute hovering with two skills on: the paper's missions use a few percent.
    fn default() -> Self {
        BatterySpec {
            initial: 100.0,
            per_second_airborne: 0.03,
            per_metre: 0.05,
            per_second_per_skill: 0.005,
            per_second_per_item: 0.01,
        }
    }
}

impl Default for SensorSpec {
    fn default() -> Self {
        SensorSpec {
            camera_h_fov_deg: 70.0,
            camera_v_fov_deg: 38.0,
            marker_min_range: 0.8,
            marker_max_range: 5.5,
            marker_max_incidence_deg: 60.0,
            footprint_radius: 0.5,
            frame_max_range: 8.0,
            position_noise: 0.0,
            marker_miss: 0.0,
            item_miss: 0.0,
        }
    }
}
