//! Snapping points onto paths through an R-tree over the paths' segments:
//! split points (docs/science.md section 1) and observed run-outs; the
//! same index finds where beta lines cross the paths.

use crate::io::input::paths::{read_points, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::InputError;
use gdal::spatial_ref::SpatialRef;
use geo::Coord;
use rstar::primitives::Line;
use rstar::{PointDistance, RTree, RTreeObject, AABB};

/// Consecutive segments of a path indexed as one object: a path may have
/// 100 000 vertices, and an R-tree node for each of ten million segments
/// took a gigabyte.
const RUN: usize = 32;

/// Up to `RUN` consecutive segments of one path (`pts` holds their
/// vertices, `RUN + 1` at most), the first of them `first`, and the box
/// around them.
struct SegmentRun<'a> {
    path: usize,
    first: usize,
    pts: &'a [Coord<f64>],
    bounds: AABB<[f64; 2]>,
}

impl RTreeObject for SegmentRun<'_> {
    type Envelope = AABB<[f64; 2]>;

    fn envelope(&self) -> AABB<[f64; 2]> {
        self.bounds
    }
}

impl PointDistance for SegmentRun<'_> {
    fn distance_2(&self, q: &[f64; 2]) -> f64 {
        self.pts
            .windows(2)
            .map(|w| Line::new([w[0].x, w[0].y], [w[1].x, w[1].y]).distance_2(q))
            .fold(f64::INFINITY, f64::min)
    }
}

/// The segments of every usable path, indexed by path position.
pub struct SegmentIndex<'a> {
    tree: RTree<SegmentRun<'a>>,
}

impl<'a> SegmentIndex<'a> {
    pub fn new(paths: &'a [VectorFeature]) -> SegmentIndex<'a> {
        let runs: Vec<SegmentRun<'a>> = paths
            .iter()
            .enumerate()
            .filter_map(|(i, f)| f.coords.as_deref().ok().map(|l| (i, l)))
            .flat_map(|(i, l)| {
                let starts = (0..l.len().saturating_sub(1)).step_by(RUN);
                starts.map(move |k| {
                    let pts = &l[k..(k + RUN + 1).min(l.len())];
                    let (lo, hi) = pts.iter().fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), c| {
                        ([lo[0].min(c.x), lo[1].min(c.y)], [hi[0].max(c.x), hi[1].max(c.y)])
                    });
                    let bounds = AABB::from_corners(lo, hi);
                    SegmentRun { path: i, first: k, pts, bounds }
                })
            })
            .collect();
        SegmentIndex { tree: RTree::bulk_load(runs) }
    }

    /// The nearest path and its distance.
    pub fn nearest(&self, at: Coord<f64>) -> Option<(usize, f64)> {
        let q = [at.x, at.y];
        self.tree.nearest_neighbor(q).map(|run| (run.path, run.distance_2(&q).sqrt()))
    }

    /// Where the segment from `a` to `b` crosses the paths: (path, point)
    /// for each crossing, in path order and then along each path. A
    /// segment that runs along a path's segment does not cross it.
    pub fn crossings(&self, a: Coord<f64>, b: Coord<f64>) -> Vec<(usize, Coord<f64>)> {
        use geo::line_intersection::{line_intersection, LineIntersection};
        let across = geo::Line::new(a, b);
        let bounds = AABB::from_corners([a.x.min(b.x), a.y.min(b.y)], [a.x.max(b.x), a.y.max(b.y)]);
        let mut found: Vec<(usize, usize, Coord<f64>)> = Vec::new();
        for run in self.tree.locate_in_envelope_intersecting(bounds) {
            for (k, w) in run.pts.windows(2).enumerate() {
                if let Some(LineIntersection::SinglePoint { intersection, .. }) =
                    line_intersection(across, geo::Line::new(w[0], w[1]))
                {
                    found.push((run.path, run.first + k, intersection));
                }
            }
        }
        found.sort_by_key(|&(path, at, _)| (path, at));
        // A crossing at a vertex the path's two segments share is one.
        found.dedup_by(|x, y| x.0 == y.0 && (x.2 - y.2).x.hypot((x.2 - y.2).y) < 1e-6);
        found.into_iter().map(|(path, _, c)| (path, c)).collect()
    }

    /// Every path within `max_dist`, ascending.
    pub fn within(&self, at: Coord<f64>, max_dist: f64) -> Vec<usize> {
        let mut near: Vec<usize> =
            self.tree.locate_within_distance([at.x, at.y], max_dist * max_dist).map(|s| s.path).collect();
        near.sort_unstable();
        near.dedup();
        near
    }
}

/// Two split points that both lie nearest one path: (id, where) each.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitTwice {
    pub first: (String, Coord<f64>),
    pub second: (String, Coord<f64>),
}

/// The split points a path uses, or the two that both claim it.
pub type PathSplits = Result<Vec<Coord<f64>>, SplitTwice>;

/// The split points of each path (by path position), and the points that
/// were left out, with the reason.
#[derive(Debug, Default)]
pub struct SplitAssignment {
    pub per_path: Vec<PathSplits>,
    pub warnings: Vec<String>,
}

/// Assigns the split points to the paths. A point belongs to the path it
/// lies nearest (within `max_dist` metres); a path nearest to none of them
/// takes those within `max_dist` of it, so that paths sharing a track (as
/// AvaFrame's avaGar paths do) share its split point, while a path that
/// crosses another keeps its own. Two points nearest one path are that
/// path's error: a path has one split point.
pub fn assign(points: &[VectorFeature], paths: &[VectorFeature], max_dist: f64, source: &str) -> SplitAssignment {
    let index = SegmentIndex::new(paths);
    let mut own: Vec<Vec<(String, Coord<f64>)>> = vec![Vec::new(); paths.len()];
    let mut shared: Vec<Vec<Coord<f64>>> = vec![Vec::new(); paths.len()];
    let mut warnings = Vec::new();
    for p in points {
        let at = match &p.coords {
            Ok(c) => c[0],
            Err(e) => {
                warnings.push(format!("split point {} in {source}: {e}; ignored", p.id));
                continue;
            }
        };
        match index.nearest(at) {
            Some((i, d)) if d <= max_dist => {
                own[i].push((p.id.clone(), at));
                for j in index.within(at, max_dist).into_iter().filter(|&j| j != i) {
                    shared[j].push(at);
                }
            }
            Some((_, d)) => warnings.push(format!(
                "split point {} in {source} at ({:.1}, {:.1}) lies {d:.0} m from the nearest path, farther than --split-max-dist {max_dist} m; ignored",
                p.id, at.x, at.y
            )),
            None => warnings.push(format!("split point {} in {source}: no path to snap it to; ignored", p.id)),
        }
    }
    let per_path = own
        .into_iter()
        .zip(shared)
        .map(|(mut own, shared)| match own.len() {
            0 => Ok(shared),
            1 => Ok(vec![own[0].1]),
            _ => {
                let second = own.swap_remove(1);
                Err(SplitTwice { first: own.swap_remove(0), second })
            }
        })
        .collect();
    SplitAssignment { per_path, warnings }
}

/// Reads a split-point layer (if any) and assigns its points to the paths.
pub fn read_and_assign(
    source: Option<&str>,
    layer: Option<&str>,
    paths: &[VectorFeature],
    max_dist: f64,
    srs: &SpatialRef,
    report: &mut LayerReport,
) -> Result<Vec<PathSplits>, InputError> {
    let Some(source) = source else { return Ok(vec![Ok(Vec::new()); paths.len()]) };
    let spec = LayerSpec {
        input: crate::io::input::Input::SplitPoints,
        source,
        layer,
        id_field: "id",
        id_field_required: false,
        layer_flag: "--split-points-layer",
    };
    let points = read_points(&spec, srs, report)?;
    let a = assign(&points, paths, max_dist, source);
    report.warnings.extend(a.warnings);
    Ok(a.per_path)
}
