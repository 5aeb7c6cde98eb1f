//! A flight drawn from above, like the paper's Figure 3: the world (bounds, zones, obstacles,
//! frames, markers, items, buckets), the flown path, and where events and faults fired.
//!
//! The input is a plain [`Scene`], so a plot needs no simulator. One drawing goes to two
//! plotters backends: [`svg`], which writes text as `<text>` elements with a font family for the
//! viewer to pick, and [`png`], a bitmap whose text is rasterized from a font embedded in the
//! binary (`bitmap`), so that a machine without fonts draws the same labels. Label
//! placement never measures text (`placement`), so both show one layout, and the bytes of
//! either depend only on the scene.

mod bitmap;
mod canvas;
mod layers;
mod placement;
mod style;

use plotters::prelude::{IntoDrawingArea, SVGBackend};
use tml_vehicle::world::World;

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

/// The picture formats a plot is drawn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format a file name's extension (any case) names: `svg` or `png`.
    pub fn of_extension(extension: &str) -> Option<Format> {
        if extension.eq_ignore_ascii_case("svg") {
            Some(Format::Svg)
        } else if extension.eq_ignore_ascii_case("png") {
            Some(Format::Png)
        } else {
            None
        }
    }
}

/// The scene drawn in `format`: the bytes of the file.
pub fn draw(scene: &Scene, format: Format) -> Result<Vec<u8>, PlotError> {
    match format {
        Format::Svg => svg(scene).map(String::into_bytes),
        Format::Png => png(scene),
    }
}

/// The scene as an SVG document; the same scene always gives the same bytes.
pub fn svg(scene: &Scene) -> Result<String, PlotError> {
    check_finite(scene)?;
    let layout = canvas::Layout::of(&scene.world.bounds);
    let mut out = String::new();
    {
        let root =
            SVGBackend::with_string(&mut out, (layout.width, layout.height)).into_drawing_area();
        canvas::draw(&root, &layout, scene)?;
    }
    Ok(out)
}

/// The scene as a PNG image (8-bit RGB), the SVG's size in pixels; the same scene always gives
/// the same bytes.
pub fn png(scene: &Scene) -> Result<Vec<u8>, PlotError> {
    check_finite(scene)?;
    let layout = canvas::Layout::of(&scene.world.bounds);
    let (w, h) = (layout.width, layout.height);
    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    {
        let root = bitmap::Bitmap::new(&mut pixels, (w, h))?.into_drawing_area();
        canvas::draw(&root, &layout, scene)?;
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(&pixels))
        .map_err(canvas::fail)?;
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
