//! The atlas's pages, the `atlas_pages` layer of runout.gpkg: page 0 is an
//! overview of every path, then one page per path in input order. Each
//! page is a rectangle that frames every feature of its path (its line,
//! beta point, run-out lines and points however far the path was
//! extended, its zones and envelope) with a margin, drawn at the smallest
//! standard scale that holds it: the rectangle is the page's map frame at
//! that scale, which the atlas fits exactly. A page carries its scale and
//! the paths layer's columns, which the page's title and text read.

use super::table::{int, text, Field, Shape, ShapeKind, Table, Value};
use crate::io::output::layer::Layer;
use std::collections::HashMap;

/// A page frames at least this many metres each way: a failed path's
/// short line still gets a readable map around it.
pub const MIN_FRAME_M: f64 = 200.0;

/// (min x, min y, max x, max y).
pub type Frame = (f64, f64, f64, f64);

/// The scales a hazard map is drawn and checked at (1:N): a page takes the
/// smallest that holds its path (`map_scales` of the job file).
pub const STANDARD_SCALES: [u32; 5] = [2_500, 5_000, 10_000, 25_000, 50_000];
/// The atlas map's frame on the page (mm): the page's rectangle is this at
/// the page's scale.
pub const MAP_FRAME_MM: (f64, f64) = (160.0, 168.0);
/// Around what a page shows, this fraction of its extent each side.
pub const MARGIN: f64 = 0.1;

/// The smallest of `scales` (ascending) at which `map_mm` holds `w` x `h`
/// metres; past the largest, the next "nice" scale (1, 2, 2.5 or 5 times
/// a power of ten), for an overview of a whole region.
///
/// ```
/// use runout::io::output::pages::scale_for;
/// let standard = [2_500, 5_000, 10_000, 25_000, 50_000];
/// // 1 200 m by 900 m in a 160 x 168 mm frame: 1:10 000 holds 1 600 x 1 680 m.
/// assert_eq!(scale_for(1200.0, 900.0, (160.0, 168.0), &standard), 10_000);
/// assert_eq!(scale_for(300.0, 100.0, (160.0, 168.0), &standard), 2_500);
/// // 30 km across: past 1:50 000 (8 km), 1:200 000 (32 km).
/// assert_eq!(scale_for(30_000.0, 1000.0, (160.0, 168.0), &standard), 200_000);
/// ```
pub fn scale_for(w: f64, h: f64, map_mm: (f64, f64), scales: &[u32]) -> u32 {
    let need = (w / (map_mm.0 / 1000.0)).max(h / (map_mm.1 / 1000.0));
    if let Some(s) = scales.iter().copied().find(|&s| s as f64 >= need) {
        return s;
    }
    let mut decade = 1.0_f64;
    loop {
        for m in [1.0, 2.0, 2.5, 5.0] {
            let s = m * decade;
            if s >= need && s >= scales.last().copied().unwrap_or(0) as f64 {
                return s.min(u32::MAX as f64) as u32;
            }
        }
        decade *= 10.0;
        if decade > 1e9 {
            return u32::MAX;
        }
    }
}

/// The map frame at the smallest standard scale that holds `f` with the
/// margin, centred on it: (the rectangle, its scale).
fn framed(f: Frame, scales: &[u32]) -> (Frame, u32) {
    let (w, h) = ((f.2 - f.0) * (1.0 + 2.0 * MARGIN), (f.3 - f.1) * (1.0 + 2.0 * MARGIN));
    let scale = scale_for(w, h, MAP_FRAME_MM, scales);
    let (hw, hh) = (MAP_FRAME_MM.0 / 2000.0 * scale as f64, MAP_FRAME_MM.1 / 2000.0 * scale as f64);
    let (cx, cy) = ((f.0 + f.2) / 2.0, (f.1 + f.3) / 2.0);
    ((cx - hw, cy - hh, cx + hw, cy + hh), scale)
}

fn grow(frame: &mut Option<Frame>, other: Frame) {
    *frame = Some(match *frame {
        None => other,
        Some(f) => (f.0.min(other.0), f.1.min(other.1), f.2.max(other.2), f.3.max(other.3)),
    });
}

/// The frame of a shape's coordinates.
fn frame_of(shape: &Shape) -> Option<Frame> {
    let mut f = None;
    let mut add = |c: &geo::Coord<f64>| {
        if c.x.is_finite() && c.y.is_finite() {
            grow(&mut f, (c.x, c.y, c.x, c.y));
        }
    };
    match shape {
        Shape::Point(c) => add(c),
        Shape::Line(cs) => cs.iter().for_each(add),
        Shape::MultiPolygon(ps) => ps.iter().flatten().flatten().for_each(add),
    }
    f
}

/// `f` widened about its centre to at least `MIN_FRAME_M` each way.
fn at_least(f: Frame) -> Frame {
    let widen = |lo: f64, hi: f64| {
        let (mid, half) = ((lo + hi) / 2.0, ((hi - lo) / 2.0).max(MIN_FRAME_M / 2.0));
        (mid - half, mid + half)
    };
    let ((x0, x1), (y0, y1)) = (widen(f.0, f.2), widen(f.1, f.3));
    (x0, y0, x1, y1)
}

fn rectangle(f: Frame) -> Shape {
    let ring = vec![
        geo::coord! { x: f.0, y: f.1 },
        geo::coord! { x: f.2, y: f.1 },
        geo::coord! { x: f.2, y: f.3 },
        geo::coord! { x: f.0, y: f.3 },
        geo::coord! { x: f.0, y: f.1 },
    ];
    Shape::MultiPolygon(vec![vec![ring]])
}

/// The pages of a run, gathered as its chunks of paths are written.
#[derive(Default)]
pub struct Pages {
    /// The paths layer's fields.
    fields: Vec<Field>,
    /// Each path's values in the paths layer, and its frame.
    paths: Vec<(Vec<Value>, Option<Frame>)>,
    /// Every path's frame together: the overview's.
    all: Option<Frame>,
}

impl Pages {
    /// Adds a chunk's paths: `paths` is its paths layer, `layers` every
    /// other map layer of the chunk (their features carry `path_id`).
    pub fn add(&mut self, paths: &Table, layers: &[&Table]) {
        if self.fields.is_empty() {
            self.fields = paths.fields.clone();
        }
        // Each row's path id as the table holds it: no copy of it per row
        // (a chunk's zone layers have some 300 000 rows).
        fn path_ids(t: &Table) -> impl Iterator<Item = (Option<&str>, &(Vec<Value>, Option<Shape>))> {
            let col = t.fields.iter().position(|f| f.name == "path_id");
            t.rows.iter().map(move |row| match col.map(|c| &row.0[c]) {
                Some(Value::Text(id)) => (Some(id.as_str()), row),
                _ => (None, row),
            })
        }
        let mut frames: HashMap<&str, Option<Frame>> = HashMap::new();
        for t in std::iter::once(&paths).chain(layers) {
            for (id, (_, shape)) in path_ids(t) {
                if let (Some(id), Some(f)) = (id, shape.as_ref().and_then(frame_of)) {
                    grow(frames.entry(id).or_default(), f);
                }
            }
        }
        for (id, (values, _)) in path_ids(paths) {
            let frame = id.and_then(|id| frames.get(id)).copied().flatten().map(at_least);
            if let Some(f) = frame {
                grow(&mut self.all, f);
            }
            self.paths.push((values.clone(), frame));
        }
    }

    /// Each page's rectangle and scale, the overview first: what
    /// `table` writes, for the contours of each page.
    pub fn frames(&self, scales: &[u32]) -> Vec<(Frame, u32)> {
        let everything = self.all.unwrap_or((0.0, 0.0, MIN_FRAME_M, MIN_FRAME_M));
        let overview = framed(everything, scales);
        std::iter::once(overview)
            .chain(self.paths.iter().map(|(_, frame)| frame.map_or(overview, |f| framed(f, scales))))
            .collect()
    }

    /// The `atlas_pages` layer: the overview first, then the paths, each
    /// at the smallest of `scales` (1:N, ascending) that holds it. A path
    /// with no geometry at all is shown on the overview's frame.
    pub fn table(self, scales: &[u32]) -> Table {
        let mut fields = vec![int("page"), text("kind"), int("scale")];
        fields.extend(self.fields.iter().cloned());
        let mut t = Table::for_layer(Layer::Pages, &fields, Some(ShapeKind::MultiPolygon));
        let everything = self.all.unwrap_or((0.0, 0.0, MIN_FRAME_M, MIN_FRAME_M));
        let (overview_frame, overview_scale) = framed(everything, scales);
        let mut overview = vec![Value::Int(0), "overview".into(), Value::Int(overview_scale as i64)];
        overview.extend(self.fields.iter().map(|f| match f.kind {
            super::table::Kind::Text | super::table::Kind::UserText => "".into(),
            _ => Value::Real(None),
        }));
        t.push(overview, Some(rectangle(overview_frame)));
        for (k, (values, frame)) in self.paths.into_iter().enumerate() {
            let (frame, scale) = frame.map_or((overview_frame, overview_scale), |f| framed(f, scales));
            let mut row = vec![Value::Int(k as i64 + 1), "path".into(), Value::Int(scale as i64)];
            row.extend(values);
            t.push(row, Some(rectangle(frame)));
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::output::table::real;
    use geo::coord;

    fn table(name: &'static str, rows: &[(&str, Shape)]) -> Table {
        let mut t = Table::new(name, &[text("path_id"), real("v", 1)], Some(ShapeKind::Line));
        for (id, s) in rows {
            t.push(vec![(*id).into(), Value::Real(Some(1.0))], Some(s.clone()));
        }
        t
    }

    #[test]
    fn a_page_frames_every_feature_of_its_path_and_no_other() {
        let paths = table(
            "paths",
            &[
                ("a", Shape::Line(vec![coord! { x: 0.0, y: 0.0 }, coord! { x: 1000.0, y: 500.0 }])),
                ("b", Shape::Line(vec![coord! { x: 5000.0, y: 0.0 }, coord! { x: 5050.0, y: 20.0 }])),
            ],
        );
        // a's run-out line lies past its drawn end (an extended path).
        let lines = table(
            "runout_lines",
            &[("a", Shape::Line(vec![coord! { x: 1500.0, y: 400.0 }, coord! { x: 1600.0, y: 700.0 }]))],
        );
        let beta = table("beta_points", &[("b", Shape::Point(coord! { x: 5020.0, y: 10.0 }))]);
        let mut pages = Pages::default();
        pages.add(&paths, &[&lines, &beta]);
        let t = pages.table(&STANDARD_SCALES);
        assert_eq!(t.rows.len(), 3);
        let frame = |row: usize| frame_of(t.rows[row].1.as_ref().unwrap()).unwrap();
        let near = |a: Frame, b: Frame| [a.0 - b.0, a.1 - b.1, a.2 - b.2, a.3 - b.3].iter().all(|d| d.abs() < 1e-6);
        assert_eq!(t.text(0, "kind"), "overview");
        assert_eq!(t.text(1, "path_id"), "a");
        // a spans 1 600 x 700 m, 1 920 x 840 m with the margins: 1:25 000
        // (4 000 x 4 200 m in the frame), centred on (800, 350).
        assert_eq!(t.text(1, "scale"), "25000");
        assert!(near(frame(1), (-1200.0, -1750.0, 2800.0, 2450.0)), "{:?}", frame(1));
        // b is 50 m by 20 m: widened about its centre to 200 m each way,
        // 240 m with the margins: 1:2 500 (400 x 420 m).
        assert_eq!(t.text(2, "scale"), "2500");
        assert!(near(frame(2), (4825.0, -200.0, 5225.0, 220.0)), "{:?}", frame(2));
        // The overview: (0, -90) to (5125, 700), 6 150 m wide with the
        // margins: 1:50 000 (8 000 m).
        assert_eq!(t.text(0, "scale"), "50000");
        assert!(near(frame(0), (2562.5 - 4000.0, 305.0 - 4200.0, 2562.5 + 4000.0, 305.0 + 4200.0)), "{:?}", frame(0));
        assert_eq!(t.text(2, "page"), "2");
    }
}
