//! A flight drawn from above, like the paper's Figure 3: the world (bounds, zones, obstacles,
//! frames, markers, items, buckets), the flown path, and where events and faults fired.
//!
//! The input is a plain [`Scene`], so a plot needs no simulator. The SVG is drawn with
//! plotters' SVG backend, which writes text as `<text>` elements with a font family and never
//! measures it: no font is loaded or bundled, and the bytes depend only on the scene.

mod canvas;
mod layers;
mod placement;
mod style;

use crate::world::World;

/// What to draw.
#[derive(Debug, Clone)]
pub struct Scene<'a> {
    pub world: &'a World,
    pub title: String,
    /// The flown path in x, y (metres), in order.
    pub path: Vec<[f64; 2]>,
    /// Events, faults and notes, each where it happened.
    pub marks: Vec<Mark>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub at: [f64; 2],
    pub label: String,
    pub kind: MarkKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkKind {
    /// A mission event that fired.
    Event,
    /// A fault: scripted, or a crash.
    Fault,
    /// Anything else worth pointing at.
    Note,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    #[error("the plot cannot show a point that is not finite: {0}")]
    NotFinite(String),
    #[error("drawing the plot failed: {0}")]
    Draw(String),
}

/// The scene as an SVG document; the same scene always gives the same bytes.
pub fn svg(scene: &Scene) -> Result<String, PlotError> {
    check_finite(scene)?;
    let layout = canvas::Layout::of(&scene.world.bounds);
    let mut out = String::new();
    canvas::draw(&mut out, &layout, scene)?;
    Ok(out)
}

fn check_finite(scene: &Scene) -> Result<(), PlotError> {
    let finite = |p: &[f64; 2]| p.iter().all(|v| v.is_finite());
    if let Some(p) = scene.path.iter().find(|p| !finite(p)) {
        return Err(PlotError::NotFinite(format!("path point {p:?}")));
    }
    if let Some(m) = scene.marks.iter().find(|m| !finite(&m.at)) {
        return Err(PlotError::NotFinite(format!(
            "mark `{}` at {:?}",
            m.label, m.at
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
