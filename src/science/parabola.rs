//! Least-squares parabola `z = a x^2 + b x + c` through a profile, for the
//! regression's z'' and H0 (docs/science.md section 3) and the radius of curvature
//! of the centripetal drag (section 4, eq. 11).

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Parabola {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl Parabola {
    /// Fits by least squares; None for fewer than three points or
    /// degenerate x.
    pub fn fit(x: &[f64], z: &[f64]) -> Option<Parabola> {
        let n = x.len();
        if n < 3 || n != z.len() {
            return None;
        }
        // Centre and scale x so that the normal equations stay well conditioned.
        let mean = x.iter().sum::<f64>() / n as f64;
        let scale = x.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
        if scale == 0.0 {
            return None;
        }
        let mut m = [[0.0; 4]; 3];
        for (&xi, &zi) in x.iter().zip(z) {
            let t = (xi - mean) / scale;
            let row = [t * t, t, 1.0];
            for r in 0..3 {
                for c in 0..3 {
                    m[r][c] += row[r] * row[c];
                }
                m[r][3] += row[r] * zi;
            }
        }
        let [a2, a1, a0] = solve3(m)?;
        // z = a2 t^2 + a1 t + a0 with t = (x - mean) / scale.
        let a = a2 / (scale * scale);
        let b = a1 / scale - 2.0 * a2 * mean / (scale * scale);
        let c = a2 * mean * mean / (scale * scale) - a1 * mean / scale + a0;
        Some(Parabola { a, b, c })
    }

    pub fn z(&self, x: f64) -> f64 {
        (self.a * x + self.b) * x + self.c
    }

    /// z'' = 2a (1/m).
    pub fn zpp(&self) -> f64 {
        2.0 * self.a
    }

    /// Height range of the parabola over [x0, x1] (m): H0 of docs/science.md section 3.
    pub fn height_range(&self, x0: f64, x1: f64) -> f64 {
        let mut zs = vec![self.z(x0), self.z(x1)];
        if self.a != 0.0 {
            let xv = -self.b / (2.0 * self.a);
            if xv > x0 && xv < x1 {
                zs.push(self.z(xv));
            }
        }
        let max = zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let min = zs.iter().cloned().fold(f64::INFINITY, f64::min);
        max - min
    }

    /// Radius of curvature `r = (1 + z'^2)^(3/2) / z''` at x (eq. 11),
    /// positive where the profile is concave (a > 0); infinite for a line.
    pub fn radius(&self, x: f64) -> f64 {
        let zp = 2.0 * self.a * x + self.b;
        (1.0 + zp * zp).powf(1.5) / self.zpp()
    }
}

/// Gaussian elimination with partial pivoting on an augmented 3x4 matrix.
fn solve3(mut m: [[f64; 4]; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let piv = (col..3).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[piv][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, piv);
        for r in 0..3 {
            if r != col {
                let f = m[r][col] / m[col][col];
                for c in col..4 {
                    m[r][c] -= f * m[col][c];
                }
            }
        }
    }
    Some([m[0][3] / m[0][0], m[1][3] / m[1][1], m[2][3] / m[2][2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exact_parabola() {
        let x: Vec<f64> = (0..200).map(|i| i as f64 * 10.0).collect();
        let z: Vec<f64> = x.iter().map(|x| 2000.0 - 0.9 * x + 2.5e-4 * x * x).collect();
        let p = Parabola::fit(&x, &z).unwrap();
        assert!((p.a - 2.5e-4).abs() < 1e-12);
        assert!((p.b + 0.9).abs() < 1e-9);
        assert!((p.c - 2000.0).abs() < 1e-6);
        assert!((p.zpp() - 5e-4).abs() < 1e-12);
        // Vertex at x = 1800 lies inside [0, 1990]: range is z(0) - z(1800).
        assert!((p.height_range(0.0, 1990.0) - (p.z(0.0) - p.z(1800.0))).abs() < 1e-6);
        assert!((p.radius(1800.0) - 1.0 / 5e-4).abs() < 1e-6);
    }
}
