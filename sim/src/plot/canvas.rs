//! The drawing surface: the picture's size from the world's bounds (one scale for x and y, so
//! the room keeps its shape), the axes, the title, and the layers drawn in order, labels last.
//! The same drawing goes to any plotters backend: SVG or a bitmap.

use super::placement::Rect;
use super::style::{self, FONT};
use super::{PlotError, Scene, layers};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use tml_vehicle::world::Bounds;

pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

const TOP: u32 = 44;
const BOTTOM: u32 = 44;
const LEFT: u32 = 64;
const RIGHT: u32 = 80;
/// The longer side of the plotting area, pixels.
const LONG_SIDE: f64 = 640.0;

pub struct Layout {
    pub width: u32,
    pub height: u32,
    x: (f64, f64),
    y: (f64, f64),
}

impl Layout {
    pub fn of(b: &Bounds) -> Self {
        let (w, h) = (b.max.x - b.min.x, b.max.y - b.min.y);
        let scale = (LONG_SIDE / w.max(h)).clamp(1.0, 200.0);
        let px = |m: f64| (m * scale).round().clamp(50.0, 4000.0) as u32;
        Layout {
            width: px(w) + LEFT + RIGHT,
            height: px(h) + TOP + BOTTOM,
            x: (b.min.x, b.max.x),
            y: (b.min.y, b.max.y),
        }
    }

    /// Where the world is drawn, inside the axes, pixels; labels stay in it.
    pub fn plot_area(&self) -> Rect {
        Rect {
            x0: (LEFT - 10) as i32,
            y0: (TOP - 10) as i32,
            x1: (self.width - RIGHT) as i32,
            y1: (self.height - (BOTTOM - 10)) as i32,
        }
    }
}

/// Draws the scene on `root`, a drawing area of the layout's size.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
    scene: &Scene,
) -> Result<(), PlotError> {
    {
        root.fill(&WHITE).map_err(fail)?;
        title(root, layout, &scene.title)?;
        let mut chart = ChartBuilder::on(root)
            .margin_top(TOP - 10)
            .margin_right(RIGHT)
            .x_label_area_size(BOTTOM - 10)
            .y_label_area_size(LEFT - 10)
            .build_cartesian_2d(layout.x.0..layout.x.1, layout.y.0..layout.y.1)
            .map_err(fail)?;
        chart
            .configure_mesh()
            .max_light_lines(0)
            .bold_line_style(style::GRID)
            .x_labels(axis_labels(layout.x))
            .y_labels(axis_labels(layout.y))
            .x_label_formatter(&|v| format!("{v}"))
            .y_label_formatter(&|v| format!("{v}"))
            .label_style((FONT, style::LABEL_SIZE))
            .x_desc("x (m)")
            .y_desc("y (m)")
            .axis_desc_style((FONT, style::LABEL_SIZE))
            .draw()
            .map_err(fail)?;
        let mut labels = layers::Labels::default();
        layers::world(&mut chart, scene.world, &mut labels)?;
        layers::flight(&mut chart, scene, &mut labels)?;
        let area = layout.plot_area();
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        debug_assert_eq!(
            (xs.start, ys.start, xs.end, ys.end),
            (area.x0, area.y0, area.x1, area.y1)
        );
        layers::labels(&chart, &labels, area)?;
        root.present().map_err(fail)?;
    }
    Ok(())
}

/// About one label per metre, at most 15 on an axis.
fn axis_labels((lo, hi): (f64, f64)) -> usize {
    ((hi - lo).round() as usize + 1).clamp(2, 15)
}

fn title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
    text: &str,
) -> Result<(), PlotError> {
    let style = TextStyle::from((FONT, style::TITLE_SIZE))
        .color(&style::TEXT)
        .pos(Pos::new(HPos::Center, VPos::Top));
    root.draw(&Text::new(
        text.to_string(),
        ((layout.width / 2) as i32, 8),
        style,
    ))
    .map_err(fail)
}

pub fn fail(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}
