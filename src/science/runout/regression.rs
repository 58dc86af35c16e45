//! Run-out from an alpha-beta regression (docs/science.md section 3).

use super::{Level, Runout, RunoutError};
use crate::science::beta::BetaPoint;
use crate::science::profile::Profile;

/// `alpha = k1 beta + k2 z'' + k3 H0 + k4 + j SD`, angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Regression {
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    pub sd: f64,
}

/// The SD levels the regression reports, in output order.
pub const SD_LEVELS: [i32; 4] = [0, -1, -2, 1];

impl Regression {
    pub fn alpha_deg(&self, beta_deg: f64, zpp: f64, h0: f64, j: i32) -> f64 {
        self.k1 * beta_deg + self.k2 * zpp + self.k3 * h0 + self.k4 + j as f64 * self.sd
    }

    /// The run-out point for alpha: the first x past the split point where
    /// `(z_top - z(x)) / x` falls to tan(alpha), the crossing taken on the
    /// terrain linear between the two profile points around it. Without a
    /// split point the search starts where that sight-line angle is largest:
    /// above it a gentle top can dip below the line without being run-out.
    pub fn runout(
        &self,
        profile: &Profile,
        beta: &BetaPoint,
        alpha_deg: f64,
        j: i32,
        split_x: Option<f64>,
    ) -> Result<Runout, RunoutError> {
        let level = Level::Sd(j);
        let tan_a = alpha_deg.to_radians().tan();
        let excess = |i: usize| (profile.z_top() - profile.z[i]) / profile.x[i] - tan_a;
        let start = split_x.unwrap_or_else(|| {
            let steepest = (1..profile.len()).max_by(|&a, &b| excess(a).total_cmp(&excess(b))).unwrap_or(1);
            profile.x[steepest]
        });
        let mut prev: Option<(f64, f64)> = None;
        for i in 1..profile.len() {
            let (x, f) = (profile.x[i], excess(i));
            if x < start {
                continue;
            }
            if f <= 0.0 {
                let x_cross = match prev {
                    // Exact crossing of the line from the top with the terrain,
                    // taken linear between the two profile points.
                    Some((xp, fp)) if fp > 0.0 => {
                        let m = (profile.z[i] - profile.z[i - 1]) / (x - xp);
                        (profile.z_top() - profile.z[i - 1] + m * xp) / (tan_a + m)
                    }
                    _ => return Err(RunoutError::AboveSplit { level, x_m: x, split_x_m: start }),
                };
                return Ok(
                    Runout::at(profile, beta, level, x_cross.clamp(start, x)).expect("crossing lies on the profile")
                );
            }
            prev = Some((x, f));
        }
        Err(RunoutError::NoCrossing { level, alpha_deg })
    }
}
