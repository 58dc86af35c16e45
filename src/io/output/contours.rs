//! The map's contour lines (`contours` in runout.gpkg): for each atlas
//! page, the terrain's contours at the interval its scale takes, every
//! fifth an index contour, labelled. Pages of one interval that overlap are
//! contoured once, over the box that holds them.

use super::pages::Frame;
use super::table::{boolean, real, Shape, ShapeKind, Table, Value};
use crate::io::output::layer::Layer;
use geo::Coord;

/// Where the contour lines come from (the DEM, opened by the application):
/// (elevation, vertices) every `interval` metres within `window`.
pub trait ContourSource {
    fn lines(&self, window: Frame, interval: f64) -> Result<Vec<ContourLine>, String>;
}

/// A contour line: its elevation (m) and its vertices.
pub type ContourLine = (f64, Vec<Coord<f64>>);

/// The contour interval of a page by its scale: (largest 1:N, interval in
/// metres), as topographic maps draw them.
pub const INTERVALS: [(u32, f64); 6] =
    [(2_500, 2.0), (5_000, 5.0), (10_000, 10.0), (25_000, 20.0), (50_000, 50.0), (u32::MAX, 100.0)];
/// Every fifth contour is an index contour, drawn heavier and labelled.
pub const INDEX_EVERY: f64 = 5.0;
/// At most this many of a run's path pages are contoured; beyond, the
/// overview's contours only (a regional run's atlas is not printed whole).
pub const MAX_PAGES: usize = 200;
/// The most DEM cells one window is contoured from (read averaged beyond).
pub const MAX_CELLS: usize = 4_000_000;

/// The scale whose contours the map window shows: the largest of the
/// run's scales.
pub fn canvas_scale(scales: &[u32]) -> u32 {
    scales.iter().copied().max().unwrap_or(50_000)
}

/// The interval of a page at 1:`scale`.
///
/// ```
/// use runout::io::output::contours::interval_for;
/// assert_eq!((interval_for(5_000), interval_for(25_000), interval_for(200_000)), (5.0, 20.0, 100.0));
/// ```
pub fn interval_for(scale: u32) -> f64 {
    INTERVALS.iter().find(|(s, _)| scale <= *s).map_or(100.0, |(_, i)| *i)
}

/// The same in QGIS's words, from the atlas page's `scale`; outside the
/// atlas (the map window), `canvas`'s: the largest of the run's scales,
/// whose contours `windows` adds over the overview's frame.
pub fn interval_expression(canvas: u32) -> String {
    let scale = format!("coalesce(attribute(@atlas_feature, 'scale'), {canvas})");
    let arms: String =
        INTERVALS[..INTERVALS.len() - 1].iter().map(|(s, i)| format!(" WHEN {scale} <= {s} THEN {i}")).collect();
    format!("CASE{arms} ELSE {} END", INTERVALS[INTERVALS.len() - 1].1)
}

/// The windows to contour: each page's frame with its interval, and the
/// overview's (`pages[0]`) again at `canvas`'s for the map window; those
/// of one interval that overlap merged into the box that holds them; the
/// path pages only up to `MAX_PAGES`.
pub fn windows(pages: &[(Frame, u32)], canvas: u32) -> Vec<(Frame, f64)> {
    let kept = if pages.len() > MAX_PAGES + 1 { &pages[..1] } else { pages };
    let mut out: Vec<(Frame, f64)> = Vec::new();
    for &(frame, scale) in kept.iter().chain(pages.first().map(|p| (p.0, canvas)).as_ref()) {
        let interval = interval_for(scale);
        let mut f = frame;
        // Merge with every window of the interval it meets, until none.
        loop {
            let meets = out.iter().position(|(g, i)| *i == interval && overlap(*g, f));
            match meets {
                Some(k) => {
                    let (g, _) = out.remove(k);
                    f = (f.0.min(g.0), f.1.min(g.1), f.2.max(g.2), f.3.max(g.3));
                }
                None => break,
            }
        }
        out.push((f, interval));
    }
    out
}

fn overlap(a: Frame, b: Frame) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// The `contours` layer of the pages: `elev_m`, `interval_m` and `index`
/// (an index contour) for each line.
pub fn table(pages: &[(Frame, u32)], canvas: u32, source: &dyn ContourSource) -> Result<Table, String> {
    let fields = [real("elev_m", 1), real("interval_m", 1), boolean("index")];
    let mut t = Table::new(Layer::Contours.name(), &fields, Some(ShapeKind::Line));
    for (window, interval) in windows(pages, canvas) {
        for (z, line) in source.lines(window, interval)? {
            let index = ((z / (interval * INDEX_EVERY)).round() * interval * INDEX_EVERY - z).abs() < 1e-6;
            t.push(vec![Value::Real(Some(z)), Value::Real(Some(interval)), index.into()], Some(Shape::Line(line)));
        }
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_of_one_interval_that_overlap_are_contoured_once() {
        let pages = [
            ((0.0, 0.0, 8000.0, 8400.0), 50_000),
            ((1000.0, 1000.0, 5000.0, 5200.0), 25_000),
            ((4000.0, 4000.0, 8000.0, 8200.0), 25_000),
            ((9000.0, 0.0, 9400.0, 420.0), 2_500),
        ];
        // The map window's contours are the overview's (1:50 000): merged.
        let mut w = windows(&pages, 50_000);
        w.sort_by(|a, b| b.1.total_cmp(&a.1));
        assert_eq!(w.len(), 3);
        assert_eq!(w[0], ((0.0, 0.0, 8000.0, 8400.0), 50.0));
        assert_eq!(w[1], ((1000.0, 1000.0, 8000.0, 8200.0), 20.0), "the two 1:25 000 pages overlap");
        assert_eq!(w[2], ((9000.0, 0.0, 9400.0, 420.0), 2.0));
        // Beyond MAX_PAGES path pages, the overview's window alone.
        let many: Vec<(Frame, u32)> =
            (0..=MAX_PAGES + 1).map(|k| ((k as f64, 0.0, k as f64 + 0.5, 1.0), 2_500)).collect();
        assert_eq!(windows(&many, 2_500).len(), 1);
        // A map window at another interval than the overview's: one more.
        assert_eq!(windows(&pages, 100_000).len(), 4);
    }

    #[test]
    fn every_fifth_contour_is_an_index_contour() {
        struct Flat;
        impl ContourSource for Flat {
            fn lines(&self, _: Frame, interval: f64) -> Result<Vec<ContourLine>, String> {
                let line = vec![Coord { x: 0.0, y: 0.0 }, Coord { x: 1.0, y: 0.0 }];
                Ok((1..=10).map(|k| (1200.0 + interval * k as f64, line.clone())).collect())
            }
        }
        let t = table(&[((0.0, 0.0, 10.0, 10.0), 25_000)], 25_000, &Flat).unwrap();
        let index: Vec<String> =
            (0..t.rows.len()).filter(|&r| t.text(r, "index") == "true").map(|r| t.text(r, "elev_m")).collect();
        // 20 m contours from 1220 m: the index every 100 m.
        assert_eq!(index, ["1300.0", "1400.0"]);
    }
}
