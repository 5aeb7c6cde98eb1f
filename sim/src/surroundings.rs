//! The world as it is now: the world file, which of its obstacles are present (an obstacle may
//! appear during the flight), where its items are and the one the vehicle carries. The queries
//! the vehicle makes of it (what it would hit, what lies below it) and what picking up and
//! dropping change.

use crate::clock::ticks;
use crate::sensors;
use crate::state::ItemState;
use tml_vehicle::geometry::{V3, solid_distance};
use tml_vehicle::world::World;

#[derive(Debug, Clone)]
pub(crate) struct Surroundings {
    world: World,
    /// By world obstacle: whether it exists now.
    present: Vec<bool>,
    /// By world obstacle: the tick it appears at, if after the start.
    appear: Vec<Option<u64>>,
    items: Vec<ItemState>,
    carrying: Option<usize>,
}

/// What a body at a point would touch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Hit<'a> {
    Obstacle(&'a str),
    /// A wall or the ceiling.
    Surface(&'static str),
}

/// An item put down.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Dropped {
    pub name: String,
    pub at: V3,
    /// Inside a bucket of its name.
    pub delivered: bool,
}

impl Surroundings {
    pub(crate) fn new(world: &World) -> Surroundings {
        Surroundings {
            present: world
                .obstacles
                .iter()
                .map(|o| o.appears_at.is_none_or(|t| ticks(t) == 0))
                .collect(),
            appear: world
                .obstacles
                .iter()
                .map(|o| o.appears_at.map(ticks).filter(|&t| t > 0))
                .collect(),
            items: world
                .items
                .iter()
                .map(|i| ItemState {
                    name: i.name.clone(),
                    position: i.position.coords.into(),
                    carried: false,
                    delivered: false,
                })
                .collect(),
            carrying: None,
            world: world.clone(),
        }
    }

    pub(crate) fn world(&self) -> &World {
        &self.world
    }

    /// By world obstacle: whether it exists now.
    pub(crate) fn present(&self) -> &[bool] {
        &self.present
    }

    pub(crate) fn items(&self) -> &[ItemState] {
        &self.items
    }

    /// The carried item, by index into `World::items`.
    pub(crate) fn carrying(&self) -> Option<usize> {
        self.carrying
    }

    /// The first obstacle from index `from` on that appears at `tick`, now present.
    pub(crate) fn reveal(&mut self, tick: u64, from: usize) -> Option<usize> {
        let i = (from..self.appear.len()).find(|&i| self.appear[i] == Some(tick))?;
        self.present[i] = true;
        Some(i)
    }

    /// The carried item goes where the vehicle goes.
    pub(crate) fn carry_along(&mut self, pos: V3) {
        if let Some(i) = self.carrying {
            self.items[i].position = pos.into();
        }
    }

    /// What a sphere of radius `r` at `p` touches: an obstacle present, a wall, the ceiling.
    pub(crate) fn hit(&self, p: V3, r: f64) -> Option<Hit<'_>> {
        let w = &self.world;
        let hit = w
            .obstacles
            .iter()
            .zip(&self.present)
            .find(|(o, present)| **present && solid_distance(o, p) < r);
        if let Some((o, _)) = hit {
            return Some(Hit::Obstacle(&o.name));
        }
        let b = w.bounds;
        if p.x - r < b.min.x || p.x + r > b.max.x || p.y - r < b.min.y || p.y + r > b.max.y {
            Some(Hit::Surface("a wall"))
        } else if p.z + r > b.ceiling {
            Some(Hit::Surface("the ceiling"))
        } else {
            None
        }
    }

    /// The nearest item not carried below `pos`, the footprint widened by `reach`.
    pub(crate) fn item_below(&self, pos: V3, reach: f64) -> Option<usize> {
        self.nearest_below(
            pos,
            self.items
                .iter()
                .enumerate()
                .filter(|(_, s)| !s.carried)
                .map(|(i, s)| (i, V3::from(s.position), reach)),
        )
    }

    /// The nearest bucket below `pos`: one of the carried item's name first, else any.
    pub(crate) fn bucket_below(&self, pos: V3) -> Option<usize> {
        let carried = self.carrying.map(|i| self.items[i].name.as_str());
        let of_name = |b: &tml_vehicle::world::Bucket| Some(b.name.as_str()) == carried;
        let below = |same: bool| {
            self.nearest_below(
                pos,
                self.world
                    .buckets
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| of_name(b) == same)
                    .map(|(i, b)| (i, b.position.coords, b.radius)),
            )
        };
        below(true).or_else(|| below(false))
    }

    fn nearest_below(
        &self,
        pos: V3,
        things: impl Iterator<Item = (usize, V3, f64)>,
    ) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for (i, at, extra) in things {
            let d = (at.xy() - pos.xy()).norm();
            if sensors::below(&self.world, pos, at, extra) && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }

    /// Item `i`, at `pos`, is carried from now on; its name.
    pub(crate) fn pick_up(&mut self, i: usize, pos: V3) -> &str {
        self.carrying = Some(i);
        let item = &mut self.items[i];
        item.carried = true;
        item.delivered = false;
        item.position = pos.into();
        &item.name
    }

    /// The carried item falls to the ground below `pos`.
    pub(crate) fn drop_below(&mut self, pos: V3) -> Option<Dropped> {
        let i = self.carrying.take()?;
        let at = V3::new(pos.x, pos.y, 0.0);
        let name = self.items[i].name.clone();
        let delivered = self
            .world
            .buckets
            .iter()
            .any(|b| b.name == name && (b.position.coords.xy() - at.xy()).norm() <= b.radius);
        let item = &mut self.items[i];
        item.carried = false;
        item.delivered = delivered;
        item.position = at.into();
        Some(Dropped {
            name,
            at,
            delivered,
        })
    }
}
