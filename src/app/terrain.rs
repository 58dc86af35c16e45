//! A path brought onto the terrain: its line checked before anything is
//! allocated for it, turned to run downhill, and its long profile sampled
//! from the DEM (docs/science.md section 0).

use crate::io::input::dem::{DemInfo, DemReader};
use crate::io::input::paths::VectorFeature;
use crate::outcome::PathError;
use crate::science::profile::{stations, Elevation, Profile, ProfileError, SampleError};
use geo::Coord;

/// Most profile points a path may have: a bound on what one path can
/// allocate, whatever its coordinates or the step.
pub const MAX_PROFILE_POINTS: usize = 1_000_000;

/// A path brought onto the terrain: its centreline turned to run downhill,
/// and its long profile (docs/science.md section 0).
pub struct OnTerrain {
    pub line: Vec<Coord<f64>>,
    pub reversed: bool,
    pub profile: Profile,
}

/// Why a path could not be brought onto the terrain; the line (oriented)
/// where it got that far.
pub struct TerrainError {
    pub line: Option<(Vec<Coord<f64>>, bool)>,
    pub error: PathError,
}

impl From<PathError> for TerrainError {
    fn from(error: PathError) -> Self {
        TerrainError { line: None, error }
    }
}

/// Bends sharper than this between profile steps make a path that turns
/// back on itself (degrees).
const MAX_BEND_DEG: f64 = 120.0;
/// A path longer than this many times its top-to-end distance winds.
const MAX_WINDING: f64 = 3.0;

/// Checks a line before anything is allocated for its profile: on the
/// DEM, a bounded number of points (its extension included), not winding.
fn check_size(line: &[Coord<f64>], ds: f64, extend_m: f64, dem: &DemInfo) -> Result<(), PathError> {
    let (x0, y0, x1, y1) = dem.extent();
    let inside = |p: Coord<f64>| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
    let off = |at: Coord<f64>, x_m: f64| -> PathError {
        ProfileError::Sample { error: crate::science::profile::SampleError::OffTerrain, at, x_m }.into()
    };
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
        return Err(PathError::TooLong { length_m: length, ds, points, max: MAX_PROFILE_POINTS });
    }
    let (first, last) = (line[0], line[line.len() - 1]);
    let straight = (last - first).x.hypot((last - first).y);
    if length > MAX_WINDING * straight {
        return Err(PathError::Winding { length_m: length, straight_m: straight });
    }
    Ok(())
}

/// A bend sharper than `MAX_BEND_DEG` between the steps of these stations;
/// a step of (near) zero length has no direction.
fn check_bends(stations: &[(f64, Coord<f64>)], ds: f64) -> Result<(), PathError> {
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
                return Err(PathError::TurnsBack { x_m: w[0].0, angle_deg: angle });
            }
        }
        prev = Some(d);
    }
    Ok(())
}

/// The points a profile reads the DEM at, for either orientation of the
/// line (`forward` holds its stations as drawn), with the stations of its
/// straight extension beyond either end.
fn needed_points(line: &[Coord<f64>], forward: &[(f64, Coord<f64>)], ds: f64, extend_m: f64) -> Vec<Coord<f64>> {
    let mut reversed = line.to_vec();
    reversed.reverse();
    let mut pts: Vec<Coord<f64>> = forward.iter().map(|s| s.1).collect();
    pts.extend(stations(&reversed, ds).into_iter().map(|s| s.1));
    if extend_m > 0.0 {
        for l in [line, &reversed[..]] {
            pts.extend(crate::science::profile::extension_stations(l, ds, extend_m).into_iter().map(|s| s.1));
        }
    }
    pts
}

pub fn on_terrain(f: &VectorFeature, reader: &DemReader, ds: f64, extend_m: f64) -> Result<OnTerrain, TerrainError> {
    let mut line = f.coords.clone().map_err(PathError::from)?;
    line.dedup();
    if line.len() < 2 {
        return Err(PathError::TooFewVertices.into());
    }
    // From here on a failed path keeps its line: the map draws it, and its
    // atlas page frames it.
    let on_the_line = |error: PathError| TerrainError { line: Some((line.clone(), false)), error };
    check_size(&line, ds, extend_m, reader.info()).map_err(on_the_line)?;
    let forward = stations(&line, ds);
    check_bends(&forward, ds).map_err(on_the_line)?;
    let grid =
        reader.grid_for(needed_points(&line, &forward, ds, extend_m)).map_err(PathError::Dem).map_err(on_the_line)?;
    let length = crate::science::profile::length(&line);
    // An end on a hole is named as the end it is: a distance "along the
    // path" would be from an end that may not be its top.
    let z_end = |at: Coord<f64>, x_m: f64, end: &str| {
        grid.elevation(at).map_err(|error| match error {
            SampleError::NoData => PathError::EndInHole { end: end.into(), x: at.x, y: at.y },
            error => PathError::from(ProfileError::Sample { error, at, x_m }),
        })
    };
    let ends =
        z_end(line[0], 0.0, "first").and_then(|first| Ok((first, z_end(*line.last().unwrap(), length, "last")?)));
    let (z_first, z_last) = ends.map_err(on_the_line)?;
    let reversed = z_first < z_last;
    if reversed {
        line.reverse();
    }
    let profile = if extend_m > 0.0 {
        Profile::extract_extended(&line, ds, &grid, extend_m)
    } else {
        Profile::extract(&line, ds, &grid)
    };
    match profile {
        Ok(profile) => Ok(OnTerrain { line, reversed, profile }),
        Err(e) => Err(TerrainError { line: Some((line, reversed)), error: e.into() }),
    }
}
