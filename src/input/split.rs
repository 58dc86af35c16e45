//! Split points, snapped onto the paths through an R-tree over the paths'
//! segments (MODEL.md section 1). A point serves every path that passes
//! within the maximum distance, not only the nearest: paths that share a
//! track (as AvaFrame's avaGar paths do) share its split point.

use crate::input::paths::VectorFeature;
use geo::Coord;
use rstar::primitives::{GeomWithData, Line};
use rstar::{PointDistance, RTree};

/// The split points that landed on each path (by path position), and the
/// points that were left out, with the reason.
#[derive(Debug, Default)]
pub struct SplitAssignment {
    pub per_path: Vec<Vec<Coord<f64>>>,
    pub warnings: Vec<String>,
}

/// Assigns each point to the paths within `max_dist` metres of it.
/// `lines[i]` is None for a path whose geometry is unusable.
pub fn assign(
    points: &[VectorFeature],
    lines: &[Option<&[Coord<f64>]>],
    max_dist: f64,
    source: &str,
) -> SplitAssignment {
    let segments: Vec<GeomWithData<Line<[f64; 2]>, usize>> = lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| l.map(|l| (i, l)))
        .flat_map(|(i, l)| {
            l.windows(2).map(move |w| GeomWithData::new(Line::new([w[0].x, w[0].y], [w[1].x, w[1].y]), i))
        })
        .collect();
    let tree = RTree::bulk_load(segments);
    let mut out = SplitAssignment { per_path: vec![Vec::new(); lines.len()], warnings: Vec::new() };
    for p in points {
        let at = match &p.coords {
            Ok(c) => c[0],
            Err(e) => {
                out.warnings.push(format!("split point {} in {source}: {e}; ignored", p.id));
                continue;
            }
        };
        let q = [at.x, at.y];
        let mut near: Vec<usize> = tree.locate_within_distance(q, max_dist * max_dist).map(|seg| seg.data).collect();
        near.sort_unstable();
        near.dedup();
        if !near.is_empty() {
            for i in near {
                out.per_path[i].push(at);
            }
            continue;
        }
        match tree.nearest_neighbor(&q) {
            Some(seg) => out.warnings.push(format!(
                "split point {} in {source} at ({:.1}, {:.1}) lies {:.0} m from the nearest path, farther than --split-max-dist {max_dist} m; ignored",
                p.id,
                at.x,
                at.y,
                seg.distance_2(&q).sqrt()
            )),
            None => out.warnings.push(format!("split point {} in {source}: no path to snap it to; ignored", p.id)),
        }
    }
    out
}
