//! The atlas's pages, the `atlas_pages` layer of runout.gpkg: page 0 is an
//! overview of every path, then one page per path in input order. Each
//! page is a rectangle that frames every feature of its path (its line,
//! beta point, run-out lines and points however far the path was
//! extended, its zones and envelope), so that the atlas, which zooms to a
//! page's rectangle with a margin, shows all of them. A page carries the
//! paths layer's columns, which the page's title and text read.

use super::table::{int, text, Field, Shape, ShapeKind, Table, Value};
use crate::io::output::layer::Layer;
use std::collections::HashMap;

/// A page frames at least this many metres each way: a failed path's
/// short line still gets a readable map around it.
pub const MIN_FRAME_M: f64 = 200.0;

/// (min x, min y, max x, max y).
pub type Frame = (f64, f64, f64, f64);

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

    /// The `atlas_pages` layer: the overview first, then the paths. A path
    /// with no geometry at all is shown on the overview's frame.
    pub fn table(self) -> Table {
        let mut fields = vec![int("page"), text("kind")];
        fields.extend(self.fields.iter().cloned());
        let mut t = Table::new(Layer::Pages.name(), &fields, Some(ShapeKind::MultiPolygon));
        let everything = self.all.unwrap_or((0.0, 0.0, MIN_FRAME_M, MIN_FRAME_M));
        let mut overview = vec![Value::Int(0), "overview".into()];
        overview.extend(self.fields.iter().map(|f| match f.kind {
            super::table::Kind::Text | super::table::Kind::UserText => "".into(),
            _ => Value::Real(None),
        }));
        t.push(overview, Some(rectangle(everything)));
        for (k, (values, frame)) in self.paths.into_iter().enumerate() {
            let mut row = vec![Value::Int(k as i64 + 1), "path".into()];
            row.extend(values);
            t.push(row, Some(rectangle(frame.unwrap_or(everything))));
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
        let t = pages.table();
        assert_eq!(t.rows.len(), 3);
        let frame = |row: usize| frame_of(t.rows[row].1.as_ref().unwrap()).unwrap();
        assert_eq!(t.text(0, "kind"), "overview");
        assert_eq!(t.text(1, "path_id"), "a");
        assert_eq!(frame(1), (0.0, 0.0, 1600.0, 700.0));
        // b is 50 m by 20 m: widened about its centre to 200 m each way.
        assert_eq!(frame(2), (4925.0, -90.0, 5125.0, 110.0));
        assert_eq!(frame(0), (0.0, -90.0, 5125.0, 700.0));
        assert_eq!(t.text(2, "page"), "2");
    }
}
