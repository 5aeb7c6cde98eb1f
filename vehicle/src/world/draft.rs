//! A world as read, before the geometry checks: the model's values with the spans they were
//! written at, so that a check can point at the part that does not fit.

use super::model::{
    BatterySpec, Bounds, Bucket, Fault, Frame, Item, Marker, Obstacle, Pose, SensorSpec,
    VehicleSpec, Zone,
};
use super::read::{At, Span};

/// One thing of the world with the spans a check points at.
#[derive(Debug, Clone)]
pub(super) struct Placed<T> {
    pub value: T,
    /// Its name, id or (when it has none) its section header.
    pub name: Span,
    /// Its position, centre or extent.
    pub at: Span,
}

#[derive(Debug, Clone, Default)]
pub(super) struct Draft {
    pub name: String,
    /// `None` when `[bounds]` is missing or broken: then nothing is checked against it.
    pub bounds: Option<At<Bounds>>,
    pub ceiling: Span,
    pub start: Option<At<Pose>>,
    pub vehicle: VehicleSpec,
    /// Where `takeoff_altitude`, `radius` and `grid_cell` were written, when they were.
    pub takeoff_altitude: Option<Span>,
    pub radius: Option<Span>,
    pub grid_cell: Option<Span>,
    pub battery: BatterySpec,
    pub sensors: SensorSpec,
    pub obstacles: Vec<Placed<Obstacle>>,
    pub markers: Vec<Placed<Marker>>,
    pub items: Vec<Placed<Item>>,
    pub buckets: Vec<Placed<Bucket>>,
    pub frames: Vec<Placed<Frame>>,
    pub zones: Vec<Placed<Zone>>,
    pub faults: Vec<Placed<Fault>>,
}
