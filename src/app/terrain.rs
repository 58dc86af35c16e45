//! A path brought onto the terrain: its line checked before anything is
//! allocated for it (`science::line_checks`), turned to run downhill, and
//! its long profile sampled from the DEM (docs/science.md section 0).

use crate::io::input::dem::DemReader;
use crate::io::input::paths::VectorFeature;
use crate::outcome::PathError;
use crate::science::line_checks::{check_bends, check_size};
use crate::science::profile::{stations, Elevation, Profile, ProfileError, SampleError};
use geo::Coord;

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
    check_size(&line, ds, extend_m, reader.info().extent()).map_err(PathError::from).map_err(on_the_line)?;
    let forward = stations(&line, ds);
    check_bends(&forward, ds).map_err(PathError::from).map_err(on_the_line)?;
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
