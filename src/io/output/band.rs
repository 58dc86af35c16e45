//! Zone polygons: a stretch of a centreline widened to a band with flat
//! ends. Each point of a band's outline depends only on where it lies along
//! the centreline, so two stretches that meet at a cut share the cut's two
//! outline vertices bit for bit: adjacent zones neither overlap nor leave a
//! gap, and a dissolve of a path's zones gives one part.

use geo::Coord;

use super::drawn::Drawn;

/// Unit normal (to the left) of the segment a -> b; None for a zero-length one.
fn normal(a: Coord<f64>, b: Coord<f64>) -> Option<Coord<f64>> {
    let d = b - a;
    let n = d.x.hypot(d.y);
    (n > 0.0).then(|| Coord { x: -d.y / n, y: d.x / n })
}

/// The miter offset at a vertex between segments of normals `n1` and `n2`:
/// the bisector, lengthened so that both offset sides stay parallel to
/// their segments, at most twice the half width (a sharp bend is bevelled
/// in effect, as the buffer of a line with a miter limit of 2 is).
fn miter(n1: Coord<f64>, n2: Coord<f64>) -> Coord<f64> {
    let m = n1 + n2;
    let len = m.x.hypot(m.y);
    if len < 1e-12 {
        return n1;
    }
    let m = m / len;
    let cos_half = m.x * n1.x + m.y * n1.y;
    m / cos_half.max(0.5)
}

/// The polygon of the band `width` across over horizontal distances `x0`
/// to `x1` along `line`: one outer ring, anticlockwise (RFC 7946), closed.
/// None when the stretch is not on the line.
///
/// ```
/// use geo::Coord;
/// use runout::io::output::{band::band, drawn::Drawn};
/// let line = Drawn::new(&[Coord { x: 0.0, y: 0.0 }, Coord { x: 100.0, y: 0.0 }]);
/// let ring = band(&line, 20.0, 40.0, 10.0).unwrap();
/// let c = |x, y| Coord { x, y };
/// assert_eq!(ring, vec![c(20.0, -5.0), c(40.0, -5.0), c(40.0, 5.0), c(20.0, 5.0), c(20.0, -5.0)]);
/// // The next stretch starts on the same two vertices.
/// let next = band(&line, 40.0, 70.0, 10.0).unwrap();
/// assert_eq!((next[0], next[3]), (ring[1], ring[2]));
/// ```
pub fn band(line: &Drawn, x0: f64, x1: f64, width: f64) -> Option<Vec<Coord<f64>>> {
    let h = width / 2.0;
    if x0 >= x1 {
        return None;
    }
    let walk = line.walk(x0, x1)?;
    let normal_of = |k: usize| {
        let (a, b) = line.segment(k);
        normal(a, b)
    };
    // Each centre point with its offset: an end point its segment's
    // normal, a vertex the miter of the segments either side.
    let last = walk.len() - 1;
    let mut centre = Vec::with_capacity(walk.len());
    for (i, &(c, k)) in walk.iter().enumerate() {
        let n = if i == 0 || i == last { normal_of(k)? } else { miter(normal_of(k - 1)?, normal_of(k)?) };
        centre.push((c, n));
    }
    let right = centre.iter().map(|&(c, n)| c - n * h);
    let left = centre.iter().rev().map(|&(c, n)| c + n * h);
    let mut ring: Vec<Coord<f64>> = right.chain(left).collect();
    ring.push(ring[0]);
    Some(ring)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    /// Twice the signed area of a ring (positive: anticlockwise).
    fn area2(r: &[Coord<f64>]) -> f64 {
        r.windows(2).map(|w| w[0].x * w[1].y - w[1].x * w[0].y).sum()
    }

    /// Around a right-angle bend the band is the exact L of width w: its
    /// area is the centreline's length times w (the miter corner adds the
    /// outer square and loses the inner one), split anywhere without loss.
    #[test]
    fn bands_tile_a_bent_line_exactly() {
        let line = Drawn::new(&[c(0.0, 0.0), c(100.0, 0.0), c(100.0, 100.0)]);
        let w = 10.0;
        let whole = band(&line, 0.0, 200.0, w).unwrap();
        assert!((area2(&whole) / 2.0 - 200.0 * w).abs() < 1e-9, "{}", area2(&whole) / 2.0);
        let cuts = [0.0, 37.5, 100.0, 150.0, 200.0];
        let pieces: Vec<Vec<Coord<f64>>> = cuts.windows(2).map(|x| band(&line, x[0], x[1], w).unwrap()).collect();
        let sum: f64 = pieces.iter().map(|p| area2(p) / 2.0).sum();
        assert!((sum - 200.0 * w).abs() < 1e-9, "{sum}");
        for pair in pieces.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            let n = (a.len() - 1) / 2;
            // a's last centre point offsets are b's first: shared exactly.
            assert_eq!(a[n - 1], b[0]);
            assert_eq!(a[n], b[b.len() - 2]);
        }
        assert!(pieces.iter().all(|p| area2(p) > 0.0), "anticlockwise");
    }

    #[test]
    fn off_the_line_is_none() {
        let line = Drawn::new(&[c(0.0, 0.0), c(100.0, 0.0)]);
        assert_eq!(band(&line, 50.0, 150.0, 10.0), None);
        assert_eq!(band(&line, 50.0, 50.0, 10.0), None);
    }
}
