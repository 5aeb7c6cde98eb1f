//! Where each label goes. No font is loaded, so a label's box is estimated from its
//! character count; labels are then placed greedily, in the order given, at the first
//! candidate position around their point whose box stays inside the plotting area and
//! meets neither a box placed before it nor the small things drawn (dots, markers). A
//! label set further out than beside its point gets a leader line; one wider than two
//! thirds of the area is broken into lines. Everything is integer pixels, so placement is
//! deterministic.

use super::style;

/// A pixel rectangle, `x0..x1` by `y0..y1`, y down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    pub fn at(corner: (i32, i32), (w, h): (i32, i32)) -> Self {
        Rect {
            x0: corner.0,
            y0: corner.1,
            x1: corner.0 + w,
            y1: corner.1 + h,
        }
    }

    /// True when the two share more than an edge.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    pub fn contains(&self, o: &Rect) -> bool {
        self.x0 <= o.x0 && o.x1 <= self.x1 && self.y0 <= o.y0 && o.y1 <= self.y1
    }

    /// The point of the rectangle nearest to `p`.
    pub fn nearest(&self, p: (i32, i32)) -> (i32, i32) {
        (p.0.clamp(self.x0, self.x1), p.1.clamp(self.y0, self.y1))
    }

    fn overlap_area(&self, o: &Rect) -> i64 {
        let w = (self.x1.min(o.x1) - self.x0.max(o.x0)).max(0);
        let h = (self.y1.min(o.y1) - self.y0.max(o.y0)).max(0);
        i64::from(w) * i64::from(h)
    }
}

/// A label to place: its point and text, and where it goes when nothing is in the way
/// (the offset of its top-left corner from the point).
#[derive(Debug, Clone)]
pub struct Label {
    pub point: (i32, i32),
    pub text: String,
    pub prefer: (i32, i32),
}

/// Where a label went: its box (the first line's top-left corner is the box's), its text
/// in lines one [`line_height`] apart, and whether it needs a line back to its point.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Placed {
    pub rect: Rect,
    pub lines: Vec<String>,
    pub leader: bool,
}

/// plotters' SVG backend writes a text's size as `size / 1.24` pixels.
pub const LABEL_PX: f64 = style::LABEL_SIZE / 1.24;
/// A sans-serif character is about 0.6 of the font size wide on average.
const CHAR_WIDTH: f64 = 0.6;
/// A line of text with room for ascenders and descenders.
const LINE_HEIGHT: f64 = 1.2;
/// Pixels between a point and a label beside it.
const GAP: i32 = 7;
/// The candidates beside a point, before the rows further out that get leader lines.
const BESIDE: usize = 8;
/// A label moved into the area farther than this from its point gets a leader line.
const LEADER_FROM: i32 = 12;
/// How many rows of candidates further out, on each side.
const RINGS: i32 = 6;

/// The estimated size of one line of text, pixels.
pub fn size(text: &str) -> (i32, i32) {
    let chars = text.chars().count() as f64;
    let w = (chars * CHAR_WIDTH * LABEL_PX).ceil() as i32;
    (w, line_height())
}

pub fn line_height() -> i32 {
    (LINE_HEIGHT * LABEL_PX).ceil() as i32
}

/// The text in lines at most `width` pixels wide, broken between words; a word wider than
/// that has a line of its own.
pub fn wrap(text: &str, width: i32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if size(&format!("{line} {word}")).0 <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

fn block(lines: &[String]) -> (i32, i32) {
    let w = lines.iter().map(|l| size(l).0).max().unwrap_or(0);
    (w, line_height() * lines.len() as i32)
}

/// Every label's place, in the order given: inside `area`, and off every box of `clear`
/// where it can be.
pub fn place(labels: &[Label], clear: &[Rect], area: Rect) -> Vec<Placed> {
    let mut taken: Vec<Rect> = Vec::with_capacity(labels.len());
    let mut out = Vec::with_capacity(labels.len());
    for label in labels {
        let lines = if size(&label.text).0 <= max_width(area) {
            vec![label.text.clone()]
        } else {
            wrap(&label.text, max_width(area))
        };
        let size = block(&lines);
        let (rect, leader) = choose(label, size, area, |r| {
            clear.iter().chain(&taken).any(|t| t.overlaps(r))
        })
        .unwrap_or_else(|| fallback(label, size, area, &taken));
        taken.push(rect);
        out.push(Placed {
            rect,
            lines,
            leader,
        });
    }
    out
}

/// The first candidate inside the area and not blocked, and whether it needs a leader:
/// those past the first few, beside the point, do.
fn choose(
    label: &Label,
    size: (i32, i32),
    area: Rect,
    blocked: impl Fn(&Rect) -> bool,
) -> Option<(Rect, bool)> {
    candidates(label, size)
        .into_iter()
        .enumerate()
        .map(|(n, c)| (Rect::at(c, size), n >= BESIDE))
        .find(|(r, _)| area.contains(r) && !blocked(r))
}

/// When every candidate is blocked: the one inside the area overlapping least, else the
/// preferred place moved into the area.
fn fallback(label: &Label, size: (i32, i32), area: Rect, taken: &[Rect]) -> (Rect, bool) {
    let overlap = |r: &Rect| taken.iter().map(|t| t.overlap_area(r)).sum::<i64>();
    let mut best: Option<(i64, Rect)> = None;
    for c in candidates(label, size) {
        let r = Rect::at(c, size);
        let o = overlap(&r);
        if area.contains(&r) && best.is_none_or(|(b, _)| o < b) {
            best = Some((o, r));
        }
    }
    let rect = best.map_or_else(|| clamp_into(label, size, area), |(_, r)| r);
    (rect, far(&rect, label.point))
}

/// Wider labels are broken into lines.
fn max_width(area: Rect) -> i32 {
    (area.x1 - area.x0) * 2 / 3
}

fn clamp_into(label: &Label, (w, h): (i32, i32), area: Rect) -> Rect {
    let x = (label.point.0 + label.prefer.0).clamp(area.x0, (area.x1 - w).max(area.x0));
    let y = (label.point.1 + label.prefer.1).clamp(area.y0, (area.y1 - h).max(area.y0));
    Rect::at((x, y), (w, h))
}

/// Top-left corners to try, in order: the preferred place and its mirror images across
/// the point, then right, left, above and below, then rows further out.
fn candidates(label: &Label, (w, h): (i32, i32)) -> Vec<(i32, i32)> {
    let (px, py) = label.point;
    let (dx, dy) = label.prefer;
    let (right, left) = (px + GAP, px - GAP - w);
    let (mid, above, below) = (py - h / 2, py - GAP - h, py + GAP);
    let centre = px - w / 2;
    let beside: [(i32, i32); BESIDE] = [
        (px + dx, py + dy),
        (px - dx - w, py + dy),
        (px + dx, py - dy - h),
        (px - dx - w, py - dy - h),
        (right, mid),
        (left, mid),
        (centre, above),
        (centre, below),
    ];
    let mut out = beside.to_vec();
    let step = h + 3;
    for k in 1..=RINGS {
        let d = k * step;
        out.extend([
            (right, mid - d),
            (right, mid + d),
            (left, mid - d),
            (left, mid + d),
            (centre, above - d),
            (centre, below + d),
        ]);
    }
    out
}

fn far(rect: &Rect, p: (i32, i32)) -> bool {
    let q = rect.nearest(p);
    let (dx, dy) = (i64::from(q.0 - p.0), i64::from(q.1 - p.1));
    dx * dx + dy * dy > i64::from(LEADER_FROM * LEADER_FROM)
}

#[cfg(test)]
mod tests {
    use super::*;

    const AREA: Rect = Rect {
        x0: 0,
        y0: 0,
        x1: 400,
        y1: 300,
    };

    fn label(point: (i32, i32), text: &str) -> Label {
        Label {
            point,
            text: text.to_string(),
            prefer: (7, -16),
        }
    }

    #[test]
    fn the_box_grows_with_the_text() {
        let (w1, h1) = size("item A");
        let (w2, h2) = size("item A picked up");
        assert!(w2 > 2 * w1 && h1 == h2 && h1 >= LABEL_PX as i32);
    }

    #[test]
    fn a_free_label_goes_where_it_prefers() {
        let placed = place(&[label((100, 100), "end")], &[], AREA);
        assert_eq!((placed[0].rect.x0, placed[0].rect.y0), (107, 84));
        assert!(!placed[0].leader);
    }

    #[test]
    fn a_label_beside_its_point_has_no_leader() {
        let mut l = label((100, 100), "red frame");
        l.prefer = (8, 8);
        assert!(!place(&[l], &[], AREA)[0].leader);
    }

    #[test]
    fn a_label_does_not_cover_a_dot() {
        let dot = Rect::at((116, 86), (8, 8));
        let r = place(&[label((100, 100), "a label")], &[dot], AREA)[0].rect;
        assert!(!r.overlaps(&dot), "{r:?}");
        assert_ne!(
            (r.x0, r.y0),
            (107, 84),
            "the preferred place covers the dot"
        );
    }

    #[test]
    fn a_label_at_the_right_edge_goes_left_of_its_point() {
        let placed = place(&[label((390, 100), "a long label here")], &[], AREA);
        let r = placed[0].rect;
        assert!(AREA.contains(&r) && r.x1 <= 390, "{r:?}");
    }

    #[test]
    fn a_label_at_the_top_goes_below() {
        let r = place(&[label((100, 2), "top")], &[], AREA)[0].rect;
        assert!(AREA.contains(&r) && r.y0 >= 2, "{r:?}");
    }

    #[test]
    fn a_crowd_at_one_point_does_not_overlap() {
        let labels: Vec<Label> = (0..12)
            .map(|i| label((200 + i % 3, 150), &format!("label number {i}")))
            .collect();
        let placed = place(&labels, &[], AREA);
        for (i, a) in placed.iter().enumerate() {
            assert!(AREA.contains(&a.rect));
            for b in &placed[i + 1..] {
                assert!(!a.rect.overlaps(&b.rect), "{a:?} {b:?}");
            }
        }
        assert!(placed.iter().any(|p| p.leader), "far labels have leaders");
    }

    #[test]
    fn a_long_label_is_broken_into_lines_inside_the_area() {
        let text = "the next request of TAKE_OFF fails (general), ".repeat(4);
        let p = &place(&[label((100, 100), text.trim_end())], &[], AREA)[0];
        assert!(p.lines.len() >= 3, "{:?}", p.lines);
        assert_eq!(p.lines.join(" "), text.trim_end());
        assert!(AREA.contains(&p.rect), "{:?}", p.rect);
        assert_eq!(p.rect.y1 - p.rect.y0, line_height() * p.lines.len() as i32);
    }

    #[test]
    fn a_word_wider_than_the_area_is_clamped_to_its_left() {
        let text = "x".repeat(200);
        let r = place(&[label((100, 100), &text)], &[], AREA)[0].rect;
        assert_eq!(r.x0, AREA.x0);
    }
}
