//! A small SVG chart: a frame with scaled axes, grid, ticks and labels, on
//! which plots draw lines, markers and text. Coordinates are written with
//! one decimal, so that the same data give the same file.

use super::table::push_real;
use std::fmt::Write;

/// Round steps for axis ticks: about `count` ticks over `range`.
pub fn nice_step(range: f64, count: f64) -> f64 {
    let raw = (range / count).max(1e-12);
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag)
}

/// A tick label with as many decimals as the step needs.
pub fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let t = format!("{v:.decimals$}");
    if t.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        t.trim_start_matches('-').to_string()
    } else {
        t
    }
}

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// An axis range in data units, widened to whole ticks.
#[derive(Debug, Clone, Copy)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub step: f64,
}

impl Axis {
    pub fn nice(lo: f64, hi: f64, ticks: f64) -> Axis {
        let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, lo + 0.5) };
        let step = nice_step(hi - lo, ticks);
        Axis { lo: (lo / step).floor() * step, hi: (hi / step).ceil() * step, step }
    }

    /// Tick values from lo to hi.
    pub fn ticks(&self) -> Vec<f64> {
        let n = ((self.hi - self.lo) / self.step).round() as usize;
        (0..=n).map(|k| self.lo + k as f64 * self.step).collect()
    }
}

/// A chart of `width` x `height` pixels with margins around the plot area.
pub struct Chart {
    pub width: f64,
    pub height: f64,
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
    pub x: Axis,
    pub y: Axis,
    body: String,
    /// What a label must not cover: the drawn lines' segments and the
    /// boxes of markers and labels, in pixels.
    segments: Vec<[(f64, f64); 2]>,
    boxes: Vec<Box2>,
}

/// A box in pixels: (x0, y0, x1, y1) with x0 <= x1, y0 <= y1.
pub type Box2 = (f64, f64, f64, f64);

/// The box of a text of `font` px at (x, y) (SVG's baseline point), for its
/// anchor: an estimate from DejaVu Sans's widest common glyphs (digits and
/// lower case, 0.62 of the font size), with a margin of 2 px all round.
pub fn text_box(x: f64, y: f64, anchor: &str, text: &str, font: f64) -> Box2 {
    let w = 0.62 * font * text.chars().count() as f64;
    let x0 = match anchor {
        "end" => x - w,
        "middle" => x - w / 2.0,
        _ => x,
    };
    (x0 - 2.0, y - 0.8 * font - 2.0, x0 + w + 2.0, y + 0.25 * font + 2.0)
}

fn overlaps(a: Box2, b: Box2) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Does the segment cross the box? (Liang-Barsky clipping.)
fn segment_hits(seg: [(f64, f64); 2], b: Box2) -> bool {
    let [(x0, y0), (x1, y1)] = seg;
    let (dx, dy) = (x1 - x0, y1 - y0);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, x0 - b.0), (dx, b.2 - x0), (-dy, y0 - b.1), (dy, b.3 - y0)] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

impl Chart {
    pub fn new(width: f64, height: f64, margins: [f64; 4], x: Axis, y: Axis) -> Chart {
        let [left, right, top, bottom] = margins;
        Chart {
            width,
            height,
            left,
            right,
            top,
            bottom,
            x,
            y,
            body: String::new(),
            segments: Vec::new(),
            boxes: Vec::new(),
        }
    }

    pub fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x.lo) / (self.x.hi - self.x.lo) * (self.width - self.left - self.right)
    }

    pub fn py(&self, y: f64) -> f64 {
        self.height - self.bottom - (y - self.y.lo) / (self.y.hi - self.y.lo) * (self.height - self.top - self.bottom)
    }

    /// Raw SVG appended to the drawing.
    pub fn raw(&mut self, svg: &str) {
        self.body.push_str(svg);
        self.body.push('\n');
    }

    pub fn text(&mut self, x: f64, y: f64, anchor: &str, extra: &str, text: &str) {
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" text-anchor=\"{anchor}\" {extra}>{}</text>",
            escape(text)
        );
    }

    /// Is this box free: inside the plot area, over no line, marker or label?
    pub fn is_free(&self, b: Box2) -> bool {
        let inside =
            b.0 >= self.left && b.2 <= self.width - self.right && b.1 >= self.top && b.3 <= self.height - self.bottom;
        inside && !self.boxes.iter().any(|o| overlaps(*o, b)) && !self.segments.iter().any(|s| segment_hits(*s, b))
    }

    /// Keeps labels off this box from now on.
    pub fn reserve(&mut self, b: Box2) {
        self.boxes.push(b);
    }

    /// Writes `text` at the first of `spots` (x, y, anchor; pixels) where it
    /// covers nothing drawn so far, else at the first; it is then itself in
    /// the way of later labels.
    pub fn label(&mut self, spots: &[(f64, f64, &str)], extra: &str, text: &str) {
        let Some(&first) = spots.first() else { return };
        let (x, y, anchor) =
            spots.iter().copied().find(|&(x, y, a)| self.is_free(text_box(x, y, a, text, 12.0))).unwrap_or(first);
        self.reserve(text_box(x, y, anchor, text, 12.0));
        self.text(x, y, anchor, extra, text);
    }

    /// Label spots around a point (pixels), nearest first: on rings of
    /// growing radius, twelve directions each, the text reaching away
    /// from the point. Far enough out, some spot is clear of every line.
    pub fn around(x: f64, y: f64) -> Vec<(f64, f64, &'static str)> {
        let mut v = Vec::new();
        for r in [8.0, 16.0, 28.0, 44.0, 64.0, 90.0, 120.0, 160.0] {
            for k in 0..12 {
                let a = (k as f64) * std::f64::consts::PI / 6.0;
                let (dx, dy) = (r * a.cos(), -r * a.sin());
                let anchor = if dx > 0.5 * r {
                    "start"
                } else if dx < -0.5 * r {
                    "end"
                } else {
                    "middle"
                };
                // Below the point the baseline goes a line lower.
                v.push((x + dx, y + dy + if dy > 0.0 { 10.0 } else { 0.0 }, anchor));
            }
        }
        v
    }

    /// A straight line from (x0, y0) to (x1, y1) in pixels, which labels
    /// keep off.
    pub fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), style: &str) {
        self.segments.push([(x0, y0), (x1, y1)]);
        self.raw(&format!("<line x1=\"{x0:.1}\" y1=\"{y0:.1}\" x2=\"{x1:.1}\" y2=\"{y1:.1}\" {style}/>"));
    }

    /// Grid lines and tick labels on the left and bottom axes.
    pub fn grid(&mut self, x_label: &str, y_label: &str) {
        let (t, b, l, r) = (self.top, self.height - self.bottom, self.left, self.width - self.right);
        for v in self.x.ticks() {
            let x = self.px(v);
            self.raw(&format!("<line x1=\"{x:.1}\" y1=\"{t:.1}\" x2=\"{x:.1}\" y2=\"{b:.1}\" stroke=\"#e3e3e3\"/>"));
            self.text(x, b + 16.0, "middle", "", &tick_label(v, self.x.step));
        }
        for v in self.y.ticks() {
            let y = self.py(v);
            self.raw(&format!("<line x1=\"{l:.1}\" y1=\"{y:.1}\" x2=\"{r:.1}\" y2=\"{y:.1}\" stroke=\"#e3e3e3\"/>"));
            self.text(l - 6.0, y + 4.0, "end", "", &tick_label(v, self.y.step));
        }
        self.raw(&format!(
            "<rect x=\"{l:.1}\" y=\"{t:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#333\"/>",
            r - l,
            b - t
        ));
        self.text((l + r) / 2.0, self.height - 10.0, "middle", "", x_label);
        let yc = (t + b) / 2.0;
        self.text(16.0, yc, "middle", &format!("transform=\"rotate(-90 16 {yc:.1})\""), y_label);
    }

    /// A polyline through data points.
    pub fn polyline(&mut self, pts: impl IntoIterator<Item = (f64, f64)>, style: &str) {
        // Plots carry thousands of points: the fast fixed-decimal writer.
        let px: Vec<(f64, f64)> = pts.into_iter().map(|(x, y)| (self.px(x), self.py(y))).collect();
        self.segments.extend(px.windows(2).map(|w| [w[0], w[1]]));
        let mut d = String::with_capacity(12 * px.len());
        for (k, &(x, y)) in px.iter().enumerate() {
            if k > 0 {
                d.push(' ');
            }
            push_real(&mut d, Some(x), 1);
            d.push(',');
            push_real(&mut d, Some(y), 1);
        }
        self.raw(&format!("<polyline points=\"{d}\" fill=\"none\" {style}/>"));
    }

    pub fn circle(&mut self, x: f64, y: f64, r: f64, fill: &str) {
        let (cx, cy) = (self.px(x), self.py(y));
        self.reserve((cx - r, cy - r, cx + r, cy + r));
        self.raw(&format!("<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{r}\" fill=\"{fill}\"/>", self.px(x), self.py(y)));
    }

    /// A hollow circle: a point shown for comparison.
    pub fn ring(&mut self, x: f64, y: f64, r: f64, stroke: &str) {
        let (cx, cy) = (self.px(x), self.py(y));
        self.reserve((cx - r, cy - r, cx + r, cy + r));
        self.raw(&format!(
            "<circle cx=\"{cx:.1}\" cy=\"{cy:.1}\" r=\"{r}\" fill=\"none\" stroke=\"{stroke}\" stroke-width=\"1.5\"/>"
        ));
    }

    pub fn finish(self, title: &str) -> String {
        let (w, h) = (self.width, self.height);
        document(w, h, title, &[self])
    }
}

/// One SVG document holding the charts (panels of the same page size).
pub fn document(width: f64, height: f64, title: &str, charts: &[Chart]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"{width}\" height=\"{height}\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">{}</text>",
        width / 2.0,
        escape(title)
    );
    for c in charts {
        s.push_str(&c.body);
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_take_round_ticks() {
        let a = Axis::nice(1043.0, 2024.0, 6.0);
        assert_eq!((a.lo, a.hi, a.step), (1000.0, 2200.0, 200.0));
        assert_eq!(a.ticks().len(), 7);
        assert_eq!(tick_label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        let c =
            Chart::new(100.0, 100.0, [10.0, 10.0, 10.0, 10.0], Axis::nice(0.0, 10.0, 5.0), Axis::nice(0.0, 10.0, 5.0));
        assert_eq!((c.px(0.0), c.px(10.0), c.py(0.0), c.py(10.0)), (10.0, 90.0, 90.0, 10.0));
    }

    /// A label is moved off a line drawn through its first spot.
    #[test]
    fn labels_avoid_lines() {
        let mut c =
            Chart::new(400.0, 400.0, [10.0, 10.0, 10.0, 10.0], Axis::nice(0.0, 10.0, 5.0), Axis::nice(0.0, 10.0, 5.0));
        c.polyline([(0.0, 5.0), (10.0, 5.0)], "");
        let y = c.py(5.0);
        let first = text_box(100.0, y + 4.0, "start", "beta", 12.0);
        assert!(!c.is_free(first), "the line crosses the first spot");
        c.label(&[(100.0, y + 4.0, "start"), (100.0, y - 6.0, "start")], "", "beta");
        assert!(c.body.contains(&format!("y=\"{:.1}\"", y - 6.0)), "{}", c.body);
        assert!(!c.is_free(text_box(100.0, y - 6.0, "start", "beta", 12.0)), "the label is reserved");
        assert!(segment_hits([(0.0, 0.0), (10.0, 10.0)], (4.0, 4.0, 6.0, 6.0)));
        assert!(!segment_hits([(0.0, 0.0), (10.0, 0.0)], (4.0, 4.0, 6.0, 6.0)));
    }
}
