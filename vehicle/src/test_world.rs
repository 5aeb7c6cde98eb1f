//! The paper's section 5.1 room, built in code for tests.

use crate::world::*;
use nalgebra::{Point2, Point3, Vector2};

/// The 9 x 14 m room (x 0..9, y -1..13), start (4, 4, 0) facing +x, the pole at (5.0, 3.8).
pub fn room() -> World {
    World {
        name: "room".into(),
        bounds: Bounds {
            min: Point2::new(0.0, -1.0),
            max: Point2::new(9.0, 13.0),
            ceiling: 3.0,
        },
        start: Pose {
            position: Point3::new(4.0, 4.0, 0.0),
            yaw_deg: 0.0,
        },
        vehicle: VehicleSpec {
            max_speed: 1.0,
            max_climb_rate: 0.7,
            max_descent_rate: 0.7,
            max_acceleration: 1.0,
            max_yaw_rate_deg: 90.0,
            takeoff_altitude: 0.7,
            takeoff_time: 3.0,
            landing_speed: 0.5,
            radius: 0.3,
            clearance: 0.2,
            grid_cell: 0.1,
            action_timeout: 60.0,
        },
        battery: BatterySpec {
            initial: 100.0,
            per_second_airborne: 0.1,
            per_metre: 0.05,
            per_second_per_skill: 0.01,
            per_second_per_item: 0.02,
        },
        sensors: SensorSpec::default(),
        obstacles: vec![Obstacle {
            name: "pole".into(),
            shape: Shape::Box {
                center: Point2::new(5.0, 3.8),
                size: Vector2::new(0.2, 0.2),
            },
            height: 1.3,
            appears_at: None,
        }],
        markers: vec![],
        items: vec![],
        buckets: vec![],
        frames: vec![],
        zones: vec![],
        faults: vec![],
    }
}

/// The room without the pole.
#[allow(dead_code)]
pub fn empty_room() -> World {
    World {
        obstacles: vec![],
        ..room()
    }
}
