//! The font the bitmap backend draws text with: Noto Sans, embedded (`ttf-noto-sans`), registered
//! with plotters under the family name the plot asks for, so that no system font is looked up.

use super::PlotError;
use super::style::FONT;
use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// Registers the embedded font once per process; every plot calls it before drawing, so that
/// text is laid out with one font whichever backend drew first.
pub fn register() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| register_font(FONT, FontStyle::Normal, ttf_noto_sans::REGULAR).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw(
            "the embedded font (Noto Sans) cannot be read".to_string(),
        ))
    }
}
