//! The PNG's drawing surface: plotters' bitmap backend, with its text drawn here from the font
//! embedded in the binary (Noto Sans, `ttf-noto-sans`) by ab_glyph, so that a machine without
//! fonts draws the same labels, and no system font is ever looked up. Text is sized and placed
//! as the SVG backend asks a viewer to (an em of `size / 1.24` pixels; the anchor's baseline
//! 0.76 em below a top, half an ex below a centre), each glyph at its advance, side bearing and
//! kerning to the subpixel, so the picture reads like the SVG.

use super::PlotError;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::prelude::{BitMapBackend, DrawingBackend};
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use std::sync::OnceLock;

/// The embedded font, parsed once.
fn font() -> Result<&'static FontRef<'static>, PlotError> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(ttf_noto_sans::REGULAR).ok())
        .as_ref()
        .ok_or_else(|| PlotError::Draw("the embedded font (Noto Sans) cannot be read".into()))
}

/// [`BitMapBackend`] with text from the embedded font.
pub struct Bitmap<'a> {
    inner: BitMapBackend<'a>,
    font: &'static FontRef<'static>,
}

impl<'a> Bitmap<'a> {
    /// A white-less canvas of `size` pixels over `pixels` (8-bit RGB rows).
    pub fn new(pixels: &'a mut [u8], size: (u32, u32)) -> Result<Self, PlotError> {
        Ok(Bitmap {
            inner: BitMapBackend::with_buffer(pixels, size),
            font: font()?,
        })
    }

    /// The glyphs of `text` at `size` (plotters' text size), with the pen starting at x = 0 on
    /// the baseline y = 0, and the advance of the whole line.
    fn layout(&self, text: &str, size: f64) -> (Vec<ab_glyph::Glyph>, f32, Metrics) {
        let em = (size / 1.24) as f32;
        let units = self.font.units_per_em().unwrap_or(1000.0);
        let scale = PxScale::from(em * self.font.height_unscaled() / units);
        let scaled = self.font.as_scaled(scale);
        let mut glyphs = Vec::with_capacity(text.len());
        let mut pen = 0.0f32;
        let mut previous = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                pen += scaled.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(scale, point(pen, 0.0)));
            pen += scaled.h_advance(id);
            previous = Some(id);
        }
        let metrics = Metrics {
            em,
            ascent: scaled.ascent(),
            descent: scaled.descent(),
        };
        (glyphs, pen, metrics)
    }
}

struct Metrics {
    em: f32,
    ascent: f32,
    descent: f32,
}

type Drawn<T, E> = Result<T, DrawingErrorKind<E>>;
type Error<'a> = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

impl<'a> DrawingBackend for Bitmap<'a> {
    type ErrorType = Error<'a>;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn<(), Self::ErrorType> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Drawn<(), Self::ErrorType> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Drawn<(), Self::ErrorType> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Drawn<(u32, u32), Self::ErrorType> {
        let (_, width, m) = self.layout(text, style.size());
        Ok((width.ceil() as u32, (m.ascent - m.descent).ceil() as u32))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Drawn<(), Self::ErrorType> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let (glyphs, width, m) = self.layout(text, style.size());
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        // An ex is about half an em.
        let baseline = match anchor.v_pos {
            VPos::Top => 0.76 * m.em,
            VPos::Center => 0.25 * m.em,
            VPos::Bottom => -0.25 * m.em,
        };
        let transform = style.transform();
        let (w, h) = self.get_size();
        for glyph in glyphs {
            let Some(outline) = self.font.outline_glyph(glyph) else {
                continue;
            };
            let bounds = outline.px_bounds();
            let mut coverage = Vec::new();
            outline.draw(|x, y, c| coverage.push((x, y, c)));
            for (x, y, c) in coverage {
                let rx = (bounds.min.x + x as f32 + dx).round() as i32;
                let ry = (bounds.min.y + y as f32 + baseline).round() as i32;
                let (tx, ty) = transform.transform(rx, ry);
                let (px, py) = (pos.0 + tx, pos.1 + ty);
                if c > 0.0 && px >= 0 && py >= 0 && px < w as i32 && py < h as i32 {
                    let ink = BackendColor {
                        alpha: color.alpha * f64::from(c.min(1.0)),
                        rgb: color.rgb,
                    };
                    self.inner.draw_pixel((px, py), ink)?;
                }
            }
        }
        Ok(())
    }
}
