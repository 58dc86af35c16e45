//! Beta points drawn by hand (docs/science.md section 1): short lines
//! across the paths, each crossing a path at that path's beta point.

use crate::io::input::paths::{read_paths, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::split::SegmentIndex;
use crate::io::input::{Input, InputError};
use crate::outcome::BetaLineError;
use gdal::spatial_ref::SpatialRef;
use geo::Coord;

/// Where a path's beta line crosses it (None: no line does), or why the
/// lines drawn for it cannot be used.
pub type PathBetaLine = Result<Option<(String, Coord<f64>)>, BetaLineError>;

/// The crossing of each path (by path position) and the lines left out,
/// with the reason.
#[derive(Debug, Default)]
pub struct BetaLineAssignment {
    pub per_path: Vec<PathBetaLine>,
    pub warnings: Vec<String>,
}

/// Assigns beta lines to the paths they cross. A line may cross several
/// paths (paths that share a run-out zone share its line); a line that
/// crosses a path more than once, or two lines crossing one path, are
/// that path's error; a line that crosses no path is a warning.
pub fn assign(lines: &[VectorFeature], paths: &[VectorFeature], source: &str) -> BetaLineAssignment {
    let index = SegmentIndex::new(paths);
    let mut per_path: Vec<PathBetaLine> = vec![Ok(None); paths.len()];
    let mut warnings = Vec::new();
    for line in lines {
        let coords = match &line.coords {
            Ok(c) => c,
            Err(e) => {
                warnings.push(format!("beta line {} in {source}: {e}; ignored", line.id));
                continue;
            }
        };
        let mut crossings: Vec<(usize, Coord<f64>)> =
            coords.windows(2).flat_map(|w| index.crossings(w[0], w[1])).collect();
        // A line crossing at one of its own vertices: its two segments
        // give the same point.
        crossings.sort_by_key(|c| c.0);
        crossings.dedup_by(|a, b| a.0 == b.0 && (a.1 - b.1).x.hypot((a.1 - b.1).y) < 1e-6);
        if crossings.is_empty() {
            let at = coords[0];
            warnings.push(format!(
                "beta line {} in {source} (from ({:.1}, {:.1})) crosses no path; ignored: draw it across the path it belongs to",
                line.id, at.x, at.y
            ));
            continue;
        }
        for group in crossings.chunk_by(|a, b| a.0 == b.0) {
            let (path, at) = group[0];
            let mine = match group.len() {
                1 => Ok(Some((line.id.clone(), at))),
                n => Err(BetaLineError::CrossesTwice { line: line.id.clone(), crossings: n, x: at.x, y: at.y }),
            };
            per_path[path] = match std::mem::replace(&mut per_path[path], Ok(None)) {
                Ok(None) => mine,
                Ok(Some((first, _))) | Err(BetaLineError::CrossesTwice { line: first, .. }) => {
                    Err(BetaLineError::TwoLines { first, second: line.id.clone() })
                }
                Err(e) => Err(e),
            };
        }
    }
    BetaLineAssignment { per_path, warnings }
}

/// A beta line as drawn, in the DEM's CRS: its id and vertices.
pub type DrawnBetaLine = (String, Vec<Coord<f64>>);

/// Reads a beta-line layer (if any) and assigns its lines to the paths;
/// also the lines themselves that have a geometry, for the map.
pub fn read_and_assign(
    source: Option<&str>,
    layer: Option<&str>,
    paths: &[VectorFeature],
    srs: &SpatialRef,
    report: &mut LayerReport,
) -> Result<(Vec<PathBetaLine>, Vec<DrawnBetaLine>), InputError> {
    let Some(source) = source else { return Ok((vec![Ok(None); paths.len()], Vec::new())) };
    let spec = LayerSpec {
        input: Input::BetaLines,
        source,
        layer,
        id_field: "id",
        id_field_required: false,
        layer_flag: "--beta-lines-layer",
    };
    let lines = read_paths(&spec, srs, report)?;
    let a = assign(&lines, paths, source);
    report.warnings.extend(a.warnings);
    let drawn = lines.into_iter().filter_map(|l| l.coords.ok().map(|c| (l.id, c))).collect();
    Ok((a.per_path, drawn))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outcome::PathAttributes;

    fn feature(index: usize, id: &str, pts: &[(f64, f64)]) -> VectorFeature {
        VectorFeature {
            index,
            id: id.into(),
            id_from_field: true,
            name: String::new(),
            attributes: Ok(PathAttributes::default()),
            coords: Ok(pts.iter().map(|&(x, y)| Coord { x, y }).collect()),
            range: None,
        }
    }

    /// Two paths down the y axis at x = 0 and x = 100; lines across them.
    #[test]
    fn lines_cross_the_paths_they_are_drawn_across() {
        let paths = [
            feature(0, "a", &[(0.0, 1000.0), (0.0, 500.0), (0.0, 0.0)]),
            feature(1, "b", &[(100.0, 1000.0), (100.0, 0.0)]),
            feature(2, "c", &[(300.0, 1000.0), (300.0, 0.0)]),
        ];
        let lines = [
            // Across a at y = 400.
            feature(0, "L1", &[(-20.0, 400.0), (20.0, 400.0)]),
            // Across b twice (a zig-zag).
            feature(1, "L2", &[(80.0, 300.0), (120.0, 310.0), (80.0, 320.0)]),
            // Across nothing.
            feature(2, "L3", &[(500.0, 300.0), (520.0, 300.0)]),
        ];
        let a = assign(&lines, &paths, "beta.gpkg");
        assert_eq!(a.per_path[0], Ok(Some(("L1".into(), Coord { x: 0.0, y: 400.0 }))));
        match &a.per_path[1] {
            Err(BetaLineError::CrossesTwice { line, crossings: 2, x, y }) => {
                assert_eq!((line.as_str(), *x), ("L2", 100.0));
                assert!((y - 305.0).abs() < 1e-9, "{y}");
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(a.per_path[2], Ok(None));
        assert_eq!(a.warnings.len(), 1);
        assert!(a.warnings[0].starts_with("beta line L3 in beta.gpkg (from (500.0, 300.0)) crosses no path"));

        // One line across both a and b gives each its crossing; a second
        // line across a is a's error.
        let lines =
            [feature(0, "M", &[(-10.0, 500.0), (110.0, 520.0)]), feature(1, "N", &[(-5.0, 200.0), (5.0, 200.0)])];
        let a = assign(&lines, &paths, "beta.gpkg");
        assert_eq!(a.per_path[0], Err(BetaLineError::TwoLines { first: "M".into(), second: "N".into() }));
        let Ok(Some((line, at))) = &a.per_path[1] else { panic!("{:?}", a.per_path[1]) };
        assert_eq!(line, "M");
        assert!((at.x - 100.0).abs() < 1e-9 && (at.y - (500.0 + 20.0 * 110.0 / 120.0)).abs() < 1e-9, "{at:?}");
    }

    /// A line through a path's vertex crosses it once.
    #[test]
    fn a_crossing_at_a_vertex_is_one() {
        let paths = [feature(0, "a", &[(0.0, 1000.0), (0.0, 500.0), (0.0, 0.0)])];
        let lines = [feature(0, "L", &[(-20.0, 500.0), (0.0, 500.0), (20.0, 500.0)])];
        let a = assign(&lines, &paths, "b");
        assert_eq!(a.per_path[0], Ok(Some(("L".into(), Coord { x: 0.0, y: 500.0 }))));
    }
}
