//! A centreline as the zone layers draw it: thinned to the vertices that
//! show at `TOLERANCE_M`, each kept vertex carrying its distance along the
//! line as given. A stretch of the profile (`x0` to `x1`, distances along
//! the given line) is cut from the thinned line at the same distances, so
//! two stretches that meet share their cut point bit for bit, and a line
//! digitised with a vertex every few centimetres is not copied into every
//! zone of every scenario (a path may have 100 000 vertices; its zones
//! and envelopes draw it some sixty times).

use geo::{Coord, LineString, Simplify};

/// How far (m) a dropped vertex may lie from the thinned line: far below
/// any DEM's cell, so a map cannot show it.
pub const TOLERANCE_M: f64 = 0.01;

/// Douglas-Peucker is applied to pieces of at most this many vertices
/// (sharing their end vertices): its recursion is as deep as a piece is
/// long in the worst case (a spiral), and its time the square of that.
const PIECE: usize = 1024;

/// A thinned centreline: `pts[k]` lies `x[k]` metres along the line as
/// given; `len[k]` is the length the segment from `pts[k]` stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    pts: Vec<Coord<f64>>,
    x: Vec<f64>,
    len: Vec<f64>,
}

impl Drawn {
    /// Thins `line`; a line whose vertices are all kept is cut exactly as
    /// `profile::sub_line` cuts it.
    ///
    /// ```
    /// use geo::Coord;
    /// use runout::io::output::drawn::Drawn;
    /// let c = |x, y| Coord { x, y };
    /// // 1001 vertices along two straight legs: three are kept.
    /// let line: Vec<_> = (0..=1000).map(|i| if i <= 500 { c(i as f64, 0.0) } else { c(500.0, (i - 500) as f64) }).collect();
    /// let drawn = Drawn::new(&line);
    /// assert_eq!(drawn.vertices(), 3);
    /// assert_eq!(drawn.sub_line(400.0, 600.0).unwrap(), vec![c(400.0, 0.0), c(500.0, 0.0), c(500.0, 100.0)]);
    /// ```
    pub fn new(line: &[Coord<f64>]) -> Drawn {
        let mut along = Vec::with_capacity(line.len());
        let mut total = 0.0;
        along.push(0.0);
        for w in line.windows(2) {
            total += (w[1] - w[0]).x.hypot((w[1] - w[0]).y);
            along.push(total);
        }
        let keep = kept(line);
        let mut drawn =
            Drawn { pts: Vec::with_capacity(keep.len()), x: Vec::with_capacity(keep.len()), len: Vec::new() };
        for &i in &keep {
            if let Some(&last) = drawn.pts.last() {
                if last == line[i] {
                    continue;
                }
                let prev = *drawn.x.last().unwrap_or(&0.0);
                // One segment kept whole keeps its own length, as sub_line
                // measures it; a longer span the sum of what it stands for.
                let one = i > 0 && line[i - 1] == last;
                drawn.len.push(if one { (line[i] - last).x.hypot((line[i] - last).y) } else { along[i] - prev });
            }
            drawn.pts.push(line[i]);
            drawn.x.push(along[i]);
        }
        drawn
    }

    /// How many vertices are drawn.
    pub fn vertices(&self) -> usize {
        self.pts.len()
    }

    /// The line's length as given (m).
    pub fn length(&self) -> f64 {
        self.x.last().copied().unwrap_or(0.0)
    }

    /// The centre points from `x0` to `x1`, each with the index of the
    /// segment it lies on (a vertex: the segment it begins, the last point:
    /// the segment it ends); None outside the line.
    pub(crate) fn walk(&self, x0: f64, x1: f64) -> Option<Vec<(Coord<f64>, usize)>> {
        if !(x0 >= -1e-9 && x1 <= self.length() + 1e-6 && x0 <= x1) || self.len.is_empty() {
            return None;
        }
        let segments = self.len.len();
        // The first segment whose end reaches x0, as a walk from the top finds it.
        let first = self.x[1..].partition_point(|&end| end < x0).min(segments - 1);
        let mut out = Vec::new();
        for k in first..segments {
            let (a, b, start, len) = (self.pts[k], self.pts[k + 1], self.x[k], self.len[k]);
            let end = self.x[k + 1];
            let at = |x: f64| a + (b - a) * ((x - start) / len).clamp(0.0, 1.0);
            if out.is_empty() {
                out.push((at(x0), k));
            }
            if x1 <= end || k + 1 == segments {
                out.push((at(x1), k));
                return Some(out);
            }
            out.push((b, k + 1));
        }
        Some(out)
    }

    /// The part of the line from `x0` to `x1`, with its drawn vertices
    /// between them; None outside the line.
    pub fn sub_line(&self, x0: f64, x1: f64) -> Option<Vec<Coord<f64>>> {
        if self.len.is_empty() {
            return (x0 >= -1e-9 && x1 <= 1e-6 && x0 <= x1).then(|| self.pts.clone()).filter(|p| !p.is_empty());
        }
        self.walk(x0, x1).map(|w| w.into_iter().map(|(c, _)| c).collect())
    }

    /// The drawn segment `k`'s end points.
    pub(crate) fn segment(&self, k: usize) -> (Coord<f64>, Coord<f64>) {
        (self.pts[k], self.pts[k + 1])
    }
}

/// The indices of `line`'s vertices to keep, in order, first and last
/// included: Douglas-Peucker on each piece, then each vertex where two
/// pieces meet dropped if every given vertex either side of it lies
/// within the tolerance of the segment that would replace it.
fn kept(line: &[Coord<f64>]) -> Vec<usize> {
    if line.len() <= 2 {
        return (0..line.len()).collect();
    }
    let mut keep = vec![0];
    let mut joins = Vec::new();
    let mut start = 0;
    while start + 1 < line.len() {
        let end = (start + PIECE - 1).min(line.len() - 1);
        let piece = LineString::from(line[start..=end].to_vec());
        keep.extend(piece.simplify_idx(TOLERANCE_M).into_iter().skip(1).map(|i| start + i));
        start = end;
        joins.push(end);
    }
    joins.pop();
    let mut out: Vec<usize> = Vec::with_capacity(keep.len());
    for (k, &i) in keep.iter().enumerate() {
        let droppable = joins.binary_search(&i).is_ok()
            && match (out.last(), keep.get(k + 1)) {
                (Some(&prev), Some(&next)) => within(line, prev, next),
                _ => false,
            };
        if !droppable {
            out.push(i);
        }
    }
    out
}

/// Whether every vertex of `line` strictly between `a` and `b` lies within
/// the tolerance of the segment from `line[a]` to `line[b]`.
fn within(line: &[Coord<f64>], a: usize, b: usize) -> bool {
    use geo::{Distance, Euclidean};
    let chord = geo::Line::new(line[a], line[b]);
    line[a + 1..b].iter().all(|&p| Euclidean.distance(p, &chord) <= TOLERANCE_M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::profile::sub_line;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    /// A line with no vertex to drop is cut bit for bit as `sub_line` cuts it.
    #[test]
    fn a_line_kept_whole_is_cut_as_sub_line_cuts_it() {
        let line: Vec<_> =
            (0..40).map(|i| c(i as f64 * 13.7, (i as f64 * 0.9).sin() * 25.0 + 0.1 * i as f64)).collect();
        let drawn = Drawn::new(&line);
        assert_eq!(drawn.vertices(), line.len());
        let total = crate::science::profile::length(&line);
        assert_eq!(drawn.length(), total);
        for (x0, x1) in [(0.0, total), (3.3, 17.9), (100.0, 100.0), (211.4, total), (0.0, 0.5)] {
            assert_eq!(drawn.sub_line(x0, x1), sub_line(&line, x0, x1), "{x0} to {x1}");
        }
        assert_eq!(drawn.sub_line(10.0, total + 1.0), None);
    }

    /// 100 001 vertices along a bent line are three drawn ones, and each
    /// cut lies where it lies on the given line (within rounding).
    #[test]
    fn a_dense_line_is_drawn_by_its_corners() {
        let n = 100_001;
        let line: Vec<_> = (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64 * 2000.0;
                if t <= 1000.0 {
                    c(t, 0.0)
                } else {
                    c(1000.0, t - 1000.0)
                }
            })
            .collect();
        let drawn = Drawn::new(&line);
        assert_eq!(drawn.vertices(), 3);
        assert!((drawn.length() - 2000.0).abs() < 1e-6);
        let part = drawn.sub_line(250.0, 1500.0).unwrap();
        assert_eq!(part.len(), 3);
        let near = |p: Coord<f64>, q: Coord<f64>| (p - q).x.hypot((p - q).y) < 1e-6;
        assert!(near(part[0], c(250.0, 0.0)) && near(part[1], c(1000.0, 0.0)) && near(part[2], c(1000.0, 500.0)));
    }

    /// A noisy line keeps every vertex more than the tolerance off; every
    /// given vertex lies within the tolerance of the drawn line.
    #[test]
    fn dropped_vertices_lie_within_the_tolerance() {
        let line: Vec<_> = (0..5000)
            .map(|i| c(i as f64 * 0.05, ((i * 7919) % 13) as f64 * 0.0012 + (i as f64 * 0.002).sin()))
            .collect();
        let drawn = Drawn::new(&line);
        assert!(drawn.vertices() < line.len() / 2, "{}", drawn.vertices());
        let ls = LineString::from(drawn.pts.clone());
        use geo::{Distance, Euclidean};
        let worst = line.iter().map(|&p| Euclidean.distance(&geo::Point::from(p), &ls)).fold(0.0, f64::max);
        assert!(worst <= TOLERANCE_M + 1e-12, "{worst}");
    }

    /// A spiral (Douglas-Peucker's worst case) of 100 000 vertices is
    /// thinned without a deep recursion.
    #[test]
    fn a_spiral_is_thinned_in_pieces() {
        let line: Vec<_> = (0..100_000)
            .map(|i| {
                let t = i as f64 * 0.01;
                c(t * t.cos(), t * t.sin())
            })
            .collect();
        let drawn = std::thread::Builder::new()
            .stack_size(256 * 1024)
            .spawn(move || Drawn::new(&line).vertices())
            .unwrap()
            .join()
            .unwrap();
        assert!(drawn > 1000, "{drawn}");
    }

    /// A line of one repeated point has nothing to draw but the point.
    #[test]
    fn repeated_points() {
        let line = vec![c(5.0, 5.0); 4];
        let drawn = Drawn::new(&line);
        assert_eq!(drawn.vertices(), 1);
        assert_eq!(drawn.sub_line(0.0, 0.0), Some(vec![c(5.0, 5.0)]));
        assert_eq!(drawn.walk(0.0, 0.0), None);
    }
}
