//! The plot's colours and text sizes, in one place.

use plotters::style::RGBColor;

pub const BOUNDS: RGBColor = RGBColor(40, 40, 40);
pub const GRID: RGBColor = RGBColor(225, 225, 225);
pub const OBSTACLE: RGBColor = RGBColor(110, 110, 110);
pub const ZONE: RGBColor = RGBColor(120, 190, 120);
pub const MARKER: RGBColor = RGBColor(20, 20, 20);
pub const ITEM: RGBColor = RGBColor(230, 140, 20);
pub const BUCKET: RGBColor = RGBColor(120, 70, 20);
pub const PATH: RGBColor = RGBColor(30, 90, 200);
pub const START: RGBColor = RGBColor(20, 150, 60);
pub const END: RGBColor = RGBColor(200, 30, 30);
pub const EVENT: RGBColor = RGBColor(130, 40, 170);
pub const FAULT: RGBColor = RGBColor(210, 20, 20);
pub const NOTE: RGBColor = RGBColor(90, 90, 90);
pub const TEXT: RGBColor = RGBColor(20, 20, 20);

/// A family name only: SVG viewers pick the font, and nothing is measured here.
pub const FONT: &str = "sans-serif";
pub const TITLE_SIZE: f64 = 20.0;
pub const LABEL_SIZE: f64 = 13.0;

/// A frame's colour word as drawn.
pub fn frame_color(word: &str) -> RGBColor {
    match word {
        "red" => RGBColor(220, 30, 30),
        "green" => RGBColor(30, 160, 50),
        "blue" => RGBColor(30, 70, 220),
        "yellow" => RGBColor(235, 200, 20),
        "orange" => RGBColor(245, 140, 20),
        "white" => RGBColor(255, 255, 255),
        _ => RGBColor(0, 0, 0),
    }
}
