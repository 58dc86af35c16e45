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
/// The most DEM cells one window is contoured from (read averaged
/// beyond): 1 000 x 1 000 draws a 160 mm map at 6 cells a millimetre, and
/// keeps the three copies the contouring holds near 24 MB.
pub const MAX_CELLS: usize = 1_000_000;

/// The interval of a page at 1:`scale`.
///
/// ```
/// use runout::io::output::contours::interval_for;
/// assert_eq!((interval_for(5_000), interval_for(25_000), interval_for(200_000)), (5.0, 20.0, 100.0));
/// ```
pub fn interval_for(scale: u32) -> f64 {
    INTERVALS.iter().find(|(s, _)| scale <= *s).map_or(100.0, |(_, i)| *i)
}

/// The same in QGIS's words, from the atlas page's `scale`.
pub fn interval_expression() -> String {
    let scale = "attribute(@atlas_feature, 'scale')";
    let arms: String =
        INTERVALS[..INTERVALS.len() - 1].iter().map(|(s, i)| format!(" WHEN {scale} <= {s} THEN {i}")).collect();
    format!("CASE{arms} ELSE {} END", INTERVALS[INTERVALS.len() - 1].1)
}

/// A window to contour: its frame, its interval, and whether it holds the
/// overview's page, whose contours the map window (outside the atlas)
/// shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub frame: Frame,
    pub interval: f64,
    pub overview: bool,
}

/// The windows to contour: each page's frame with its interval, those of
/// one interval that overlap merged into the box that holds them; the
/// path pages (after the overview, `pages[0]`) only up to `MAX_PAGES`.
pub fn windows(pages: &[(Frame, u32)]) -> Vec<Window> {
    let kept = if pages.len() > MAX_PAGES + 1 { &pages[..1] } else { pages };
    let mut out: Vec<Window> = Vec::new();
    for (k, &(frame, scale)) in kept.iter().enumerate() {
        let mut w = Window { frame, interval: interval_for(scale), overview: k == 0 };
        // Merge with every window of the interval it meets, until none.
        while let Some(i) = out.iter().position(|o| o.interval == w.interval && overlap(o.frame, w.frame)) {
            let (g, f) = (out.remove(i), w.frame);
            w.frame = (f.0.min(g.frame.0), f.1.min(g.frame.1), f.2.max(g.frame.2), f.3.max(g.frame.3));
            w.overview |= g.overview;
        }
        out.push(w);
    }
    out
}

fn overlap(a: Frame, b: Frame) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// The `contours` layer of the pages: `elev_m`, `interval_m`, `index` (an
/// index contour) and `map_window` (the overview's: what the map window
/// shows outside the atlas) for each line.
pub fn table(pages: &[(Frame, u32)], source: &dyn ContourSource) -> Result<Table, String> {
    let fields = [real("elev_m", 1), real("interval_m", 1), boolean("index"), boolean("map_window")];
    let mut t = Table::for_layer(Layer::Contours, &fields, Some(ShapeKind::Line));
    for w in windows(pages) {
        let interval = w.interval;
        for (z, line) in source.lines(w.frame, interval)? {
            let index = ((z / (interval * INDEX_EVERY)).round() * interval * INDEX_EVERY - z).abs() < 1e-6;
            let values = vec![Value::Real(Some(z)), Value::Real(Some(interval)), index.into(), w.overview.into()];
            t.push(values, Some(Shape::Line(line)));
        }
    }
    Ok(t)
}

/// Which contours a map shows: on an atlas page those of its interval,
/// in the map window (no atlas page) the overview's.
pub fn shown_expression() -> String {
    format!(
        "CASE WHEN @atlas_feature IS NULL THEN \"map_window\" ELSE \"interval_m\" = ({}) END",
        interval_expression()
    )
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
        let w = windows(&pages);
        let window = |frame, interval, overview| Window { frame, interval, overview };
        assert_eq!(w.len(), 3);
        assert_eq!(w[0], window((0.0, 0.0, 8000.0, 8400.0), 50.0, true));
        assert_eq!(w[1], window((1000.0, 1000.0, 8000.0, 8200.0), 20.0, false), "the two 1:25 000 pages overlap");
        assert_eq!(w[2], window((9000.0, 0.0, 9400.0, 420.0), 2.0, false));
        // Beyond MAX_PAGES path pages, the overview's window alone.
        let many: Vec<(Frame, u32)> =
            (0..=MAX_PAGES + 1).map(|k| ((k as f64, 0.0, k as f64 + 0.5, 1.0), 2_500)).collect();
        assert_eq!(windows(&many).len(), 1);
        // A path page of the overview's interval within it: one window,
        // the map window's.
        let same = [((0.0, 0.0, 8000.0, 8400.0), 25_000), ((100.0, 100.0, 4100.0, 4300.0), 25_000)];
        assert_eq!(windows(&same), vec![window((0.0, 0.0, 8000.0, 8400.0), 20.0, true)]);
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
        let t = table(&[((0.0, 0.0, 10.0, 10.0), 25_000)], &Flat).unwrap();
        let index: Vec<String> =
            (0..t.rows.len()).filter(|&r| t.text(r, "index") == "true").map(|r| t.text(r, "elev_m")).collect();
        // 20 m contours from 1220 m: the index every 100 m.
        assert_eq!(index, ["1300.0", "1400.0"]);
    }
}
