//! A small SVG chart: a frame with scaled axes, grid, ticks and labels, on
//! which plots draw lines, markers and text. Coordinates are written with
//! one decimal, so that the same data give the same file.

use super::table::format_real;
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
}

impl Chart {
    pub fn new(width: f64, height: f64, margins: [f64; 4], x: Axis, y: Axis) -> Chart {
        let [left, right, top, bottom] = margins;
        Chart { width, height, left, right, top, bottom, x, y, body: String::new() }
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
        let one = |v: f64| format_real(Some(v), 1);
        let d: Vec<String> = pts.into_iter().map(|(x, y)| format!("{},{}", one(self.px(x)), one(self.py(y)))).collect();
        self.raw(&format!("<polyline points=\"{}\" fill=\"none\" {style}/>", d.join(" ")));
    }

    pub fn circle(&mut self, x: f64, y: f64, r: f64, fill: &str) {
        self.raw(&format!("<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{r}\" fill=\"{fill}\"/>", self.px(x), self.py(y)));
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

impl Chart {}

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
}
