//! The beta point: where the slope first declines to the threshold angle
//! (docs/science.md section 1).

use crate::science::profile::Profile;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BetaParams {
    /// Threshold slope angle (degrees), 10 in the paper.
    pub angle_deg: f64,
    /// Shortest unbroken run of candidate points (m), so that a short bench
    /// in the track is not taken for the run-out zone.
    pub min_run_m: f64,
}

impl Default for BetaParams {
    fn default() -> Self {
        BetaParams { angle_deg: 10.0, min_run_m: 30.0 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BetaPoint {
    /// Profile index of the beta point.
    pub index: usize,
    /// Horizontal distance from the top, X_beta (m).
    pub x: f64,
    /// Slope distance from the top (m).
    pub s: f64,
    pub z: f64,
    /// The beta angle: atan((z_top - z_beta) / X_beta), degrees.
    pub beta_deg: f64,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BetaError {
    NeverFlattens { angle_deg: f64, min_run_m: f64 },
    NeverSteep { angle_deg: f64 },
}

impl std::error::Error for BetaError {}

impl std::fmt::Display for BetaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BetaError::NeverFlattens { angle_deg, min_run_m } => write!(
                f,
                "slope never declines to {angle_deg} degrees for {min_run_m} m: extend the path into the run-out zone"
            ),
            BetaError::NeverSteep { angle_deg } => {
                write!(f, "path is nowhere steeper than {angle_deg} degrees: check that it starts in the starting zone")
            }
        }
    }
}

/// Finds the beta point: the first candidate (slope at or below the
/// threshold) followed by an unbroken run of candidates at least
/// `min_run_m` long, the run measured from its first point to its last
/// (docs/science.md section 1). `split_x`: horizontal distance of the split point
/// from the top; candidates must lie at or below it. Without one, candidates
/// lie below the first point steeper than the threshold.
pub fn find_beta(profile: &Profile, params: &BetaParams, split_x: Option<f64>) -> Result<BetaPoint, BetaError> {
    let n = profile.len();
    let is_candidate = |i: usize| profile.slope_deg(i) <= params.angle_deg;
    let first = match split_x {
        Some(sx) => (1..n).find(|&i| profile.x[i] >= sx).unwrap_or(n),
        None => match (1..n).find(|&i| !is_candidate(i)) {
            Some(steep) => steep + 1,
            None => return Err(BetaError::NeverSteep { angle_deg: params.angle_deg }),
        },
    };
    let mut i = first;
    // The beta point lies on the drawn path, not on an --extend-runout extension.
    while i < n && profile.x[i] <= profile.x_drawn_end + 1e-9 {
        if !is_candidate(i) {
            i += 1;
            continue;
        }
        // The run that follows i: candidates i+1..=k, unbroken, measured
        // from its first point to its last.
        let mut k = i;
        while k + 1 < n && is_candidate(k + 1) && (k == i || profile.x[k] - profile.x[i + 1] < params.min_run_m - 1e-9)
        {
            k += 1;
        }
        let run = if k > i { profile.x[k] - profile.x[i + 1] } else { 0.0 };
        if run >= params.min_run_m - 1e-9 && (k > i || params.min_run_m <= 0.0) {
            let x = profile.x[i];
            let z = profile.z[i];
            return Ok(BetaPoint {
                index: i,
                x,
                s: profile.s[i],
                z,
                beta_deg: ((profile.z_top() - z) / x).atan().to_degrees(),
            });
        }
        i = k + 1;
    }
    Err(BetaError::NeverFlattens { angle_deg: params.angle_deg, min_run_m: params.min_run_m })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(z: impl Fn(f64) -> f64, len: f64, ds: f64) -> Profile {
        Profile::along_x(z, len, ds)
    }

    /// A 30 degree plane for 1000 m meeting a flat run-out: the beta point
    /// is the first point on the flat, and beta is 30 degrees.
    #[test]
    fn plane_meeting_flat() {
        let t = 30f64.to_radians().tan();
        let p = profile(|x| 1000.0 - t * x.min(1000.0), 1500.0, 10.0);
        let b = find_beta(&p, &BetaParams::default(), None).unwrap();
        assert_eq!(b.x, 1010.0);
        assert!((b.beta_deg - (1000.0 * t / 1010.0).atan().to_degrees()).abs() < 1e-9);
    }

    #[test]
    fn short_bench_is_not_the_run_out_zone() {
        // 20 m of flat bench at 400..420 m, then steep again.
        let t = 30f64.to_radians().tan();
        let z = move |x: f64| {
            let steep = |x: f64| t * x;
            let drop = if x <= 400.0 {
                steep(x)
            } else if x <= 420.0 {
                steep(400.0)
            } else {
                steep(x - 20.0)
            };
            let drop = drop.min(steep(980.0));
            2000.0 - drop
        };
        let p = profile(z, 1500.0, 10.0);
        let b = find_beta(&p, &BetaParams::default(), None).unwrap();
        assert_eq!(b.x, 1010.0);
    }

    #[test]
    fn split_point_excludes_points_above_it() {
        let t = 30f64.to_radians().tan();
        // Flat bench of 100 m at 400..500 m would be taken without a split.
        let z = move |x: f64| 2000.0 - t * (x.min(400.0) + (x - 500.0).clamp(0.0, 500.0));
        let p = profile(z, 1500.0, 10.0);
        assert_eq!(find_beta(&p, &BetaParams::default(), None).unwrap().x, 410.0);
        assert_eq!(find_beta(&p, &BetaParams::default(), Some(600.0)).unwrap().x, 1010.0);
    }

    #[test]
    fn never_flattens_is_an_error() {
        let p = profile(|x| 1000.0 - 0.5 * x, 1000.0, 10.0);
        assert!(matches!(find_beta(&p, &BetaParams::default(), None), Err(BetaError::NeverFlattens { .. })));
    }
}
