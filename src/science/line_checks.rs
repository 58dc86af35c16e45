//! A path's line checked before a profile is sampled along it (docs/
//! science.md section 0): on the terrain's extent, a bounded number of
//! profile points, not winding, not turning back on itself. Each check
//! runs before anything is allocated for the path's profile.

use geo::Coord;

/// Most profile points a path may have: a bound on what one path can
/// allocate, whatever its coordinates or the step.
pub const MAX_PROFILE_POINTS: usize = 1_000_000;

/// Why a line cannot carry a profile.
#[derive(Debug, Clone, PartialEq)]
pub enum LineError {
    /// It leaves the terrain at `at`, `x_m` along it.
    OffTerrain { at: Coord<f64>, x_m: f64 },
    /// Its profile (and extension) would have `points` points, more than `max`.
    TooLong { length_m: f64, ds: f64, points: f64, max: usize },
    /// It is more than `MAX_WINDING` times as long as from top to end.
    Winding { length_m: f64, straight_m: f64 },
    /// It bends by more than `MAX_BEND_DEG` between two steps, `x_m` along it.
    TurnsBack { x_m: f64, angle_deg: f64 },
}

/// The terrain's extent: (x min, y min, x max, y max).
pub type Extent = (f64, f64, f64, f64);

/// Bends sharper than this between profile steps make a path that turns
/// back on itself (degrees).
pub const MAX_BEND_DEG: f64 = 120.0;
/// A path longer than this many times its top-to-end distance winds.
pub const MAX_WINDING: f64 = 3.0;

/// Checks a line before anything is allocated for its profile: on the
/// DEM, a bounded number of points (its extension included), not winding.
pub fn check_size(line: &[Coord<f64>], ds: f64, extend_m: f64, extent: Extent) -> Result<(), LineError> {
    let (x0, y0, x1, y1) = extent;
    let inside = |p: Coord<f64>| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
    let off = |at: Coord<f64>, x_m: f64| LineError::OffTerrain { at, x_m };
    if !inside(line[0]) {
        return Err(off(line[0], 0.0));
    }
    let mut along = 0.0;
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).x.hypot((b - a).y);
        if !inside(b) {
            // Where the segment crosses the DEM's edge: the largest t with
            // a + t (b - a) still inside, each axis in turn.
            let mut t: f64 = 1.0;
            for (from, d, lo, hi) in [(a.x, b.x - a.x, x0, x1), (a.y, b.y - a.y, y0, y1)] {
                if d > 0.0 && from + d > hi {
                    t = t.min((hi - from) / d);
                } else if d < 0.0 && from + d < lo {
                    t = t.min((lo - from) / d);
                }
            }
            let t = t.clamp(0.0, 1.0);
            return Err(off(a + (b - a) * t, along + t * len));
        }
        along += len;
    }
    let length = crate::science::profile::length(line);
    let points = (length + extend_m) / ds + 2.0;
    if !(points <= MAX_PROFILE_POINTS as f64) {
        return Err(LineError::TooLong { length_m: length, ds, points, max: MAX_PROFILE_POINTS });
    }
    let (first, last) = (line[0], line[line.len() - 1]);
    let straight = (last - first).x.hypot((last - first).y);
    if length > MAX_WINDING * straight {
        return Err(LineError::Winding { length_m: length, straight_m: straight });
    }
    Ok(())
}

/// A bend sharper than `MAX_BEND_DEG` between the steps of these stations;
/// a step of (near) zero length has no direction.
pub fn check_bends(stations: &[(f64, Coord<f64>)], ds: f64) -> Result<(), LineError> {
    let mut prev: Option<Coord<f64>> = None;
    for w in stations.windows(2) {
        let d = w[1].1 - w[0].1;
        let n = d.x.hypot(d.y);
        if n < 1e-6 * ds {
            continue;
        }
        let d = d / n;
        if let Some(p) = prev {
            let angle = (p.x * d.x + p.y * d.y).clamp(-1.0, 1.0).acos().to_degrees();
            if angle > MAX_BEND_DEG {
                return Err(LineError::TurnsBack { x_m: w[0].0, angle_deg: angle });
            }
        }
        prev = Some(d);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    const EXTENT: Extent = (0.0, 0.0, 1000.0, 1000.0);

    #[test]
    fn a_line_leaving_the_terrain_is_placed_where_it_crosses_the_edge() {
        // From (500, 500) east past x = 1000: out at (1000, 500), 500 m along.
        let e = check_size(&[c(500.0, 500.0), c(1500.0, 500.0)], 10.0, 0.0, EXTENT).unwrap_err();
        assert_eq!(e, LineError::OffTerrain { at: c(1000.0, 500.0), x_m: 500.0 });
        let e = check_size(&[c(-1.0, 500.0), c(500.0, 500.0)], 10.0, 0.0, EXTENT).unwrap_err();
        assert_eq!(e, LineError::OffTerrain { at: c(-1.0, 500.0), x_m: 0.0 });
    }

    #[test]
    fn a_line_too_long_for_its_step_or_winding_is_refused() {
        // 900 m at 0.0005 m: 1.8 million points and 2.
        let e = check_size(&[c(50.0, 50.0), c(950.0, 50.0)], 0.0005, 0.0, EXTENT).unwrap_err();
        assert!(
            matches!(e, LineError::TooLong { points, max: MAX_PROFILE_POINTS, .. } if points == 900.0 / 0.0005 + 2.0)
        );
        // 400 m there and 399 m back: 799 m long, 1 m from top to end.
        let e = check_size(&[c(100.0, 100.0), c(500.0, 100.0), c(101.0, 100.0)], 10.0, 0.0, EXTENT).unwrap_err();
        assert_eq!(e, LineError::Winding { length_m: 799.0, straight_m: 1.0 });
        assert_eq!(check_size(&[c(100.0, 100.0), c(500.0, 400.0)], 10.0, 0.0, EXTENT), Ok(()));
    }

    #[test]
    fn a_bend_sharper_than_120_degrees_is_a_line_turning_back() {
        // East, then 135 degrees round to north-west: turns back at 10 m.
        let stations = [(0.0, c(0.0, 0.0)), (10.0, c(10.0, 0.0)), (20.0, c(10.0 - 7.0710678, 7.0710678))];
        match check_bends(&stations, 10.0) {
            Err(LineError::TurnsBack { x_m, angle_deg }) => assert!(x_m == 10.0 && (angle_deg - 135.0).abs() < 1e-4),
            other => panic!("{other:?}"),
        }
        // A right angle is a bend, not a turn back.
        let stations = [(0.0, c(0.0, 0.0)), (10.0, c(10.0, 0.0)), (20.0, c(10.0, 10.0))];
        assert_eq!(check_bends(&stations, 10.0), Ok(()));
    }
}
