//! What a world file's optional `[sensors]` keys default to: an AR.Drone 2.0's camera indoors
//! (docs/world.md lists each). `[vehicle]` and `[battery]` default to `crate::spec`'s table,
//! which a profile's `[vehicle]` shares.

use super::model::SensorSpec;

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
