//! Which observed run-out belongs to which path: by id where both layers
//! carry one, else by distance; and what the fit leaves out, in words.

use crate::io::input::paths::VectorFeature;
use crate::io::input::split;
use geo::Coord;
use std::collections::BTreeMap;

/// A path or an observed point the fit left out, and why, in words.
#[derive(Debug, Clone)]
pub struct LeftOut {
    /// The path's id and name, where it is a path (not a point) left out.
    pub path: Option<(String, String)>,
    pub message: String,
}

impl LeftOut {
    pub(super) fn point(message: String) -> LeftOut {
        LeftOut { path: None, message }
    }

    pub(super) fn path(f: &VectorFeature, message: String) -> LeftOut {
        LeftOut { path: Some((f.id.clone(), f.name.clone())), message }
    }
}

/// Matches observed points to paths: by id where both layers carry the id
/// attribute, else each point to the nearest path within `max_dist`.
/// Returns each path's point, and the reasons for what was not matched.
pub(super) fn match_points(
    paths: &[VectorFeature],
    points: &[VectorFeature],
    max_dist: f64,
) -> (Vec<Option<Coord<f64>>>, Vec<LeftOut>) {
    let mut per_path: Vec<Vec<(String, Coord<f64>)>> = vec![Vec::new(); paths.len()];
    let mut notes = Vec::new();
    let by_id = paths.iter().any(|p| p.id_from_field) && points.iter().any(|p| p.id_from_field);
    let segments = split::SegmentIndex::new(paths);
    let index: BTreeMap<&str, usize> = paths.iter().enumerate().map(|(i, p)| (p.id.as_str(), i)).collect();
    for pt in points {
        let at = match &pt.coords {
            Ok(c) => c[0],
            Err(e) => {
                notes.push(LeftOut::point(format!("observed run-out {}: {e}; left out", pt.id)));
                continue;
            }
        };
        let target = if by_id {
            match index.get(pt.id.as_str()) {
                Some(&i) => Some(i),
                None => {
                    notes.push(LeftOut::point(format!(
                        "observed run-out {}: no path has id {}; left out",
                        pt.id, pt.id
                    )));
                    None
                }
            }
        } else {
            match segments.nearest(at) {
                Some((i, d)) if d <= max_dist => Some(i),
                Some((_, d)) => {
                    notes.push(LeftOut::point(format!(
                        "observed run-out {} lies {d:.0} m from the nearest path, farther than --match-max-dist {max_dist} m; left out",
                        pt.id
                    )));
                    None
                }
                None => None,
            }
        };
        if let Some(i) = target {
            per_path[i].push((pt.id.clone(), at));
        }
    }
    let mut out = vec![None; paths.len()];
    for (i, pts) in per_path.into_iter().enumerate() {
        match pts.len() {
            0 => {}
            1 => out[i] = Some(pts[0].1),
            _ => {
                let ids: Vec<&str> = pts.iter().map(|p| p.0.as_str()).collect();
                notes.push(LeftOut::path(
                    &paths[i],
                    format!(
                        "path {} has {} observed run-outs ({}): keep one, the farthest reach seen; path left out",
                        paths[i].id,
                        pts.len(),
                        ids.join(", ")
                    ),
                ));
            }
        }
    }
    (out, notes)
}
