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
    /// The regression as a formula, each term with its own sign and the
    /// terms whose coefficient is zero left out.
    ///
    /// ```
    /// use runout::science::runout::regression::Regression;
    /// let austria = Regression { k1: 1.05, k2: -3130.0, k3: 0.0, k4: -2.38, sd: 1.25 };
    /// assert_eq!(austria.formula(), "alpha = 1.05 beta − 3130 z'' − 2.38 (SD 1.25°)");
    /// let plain = Regression { k1: 0.96, k2: 0.0, k3: 0.0, k4: 0.0, sd: 2.3 };
    /// assert_eq!(plain.formula(), "alpha = 0.96 beta (SD 2.3°)");
    /// ```
    pub fn formula(&self) -> String {
        use crate::science::numbers::shown;
        let mut s = format!("alpha = {} beta", shown(self.k1));
        for (k, term) in [(self.k2, " z''"), (self.k3, " H0"), (self.k4, "")] {
            if k != 0.0 {
                let sign = if k < 0.0 { '−' } else { '+' };
                s += &format!(" {sign} {}{term}", shown(k.abs()));
            }
        }
        s + &format!(" (SD {}°)", shown(self.sd))
    }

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
                    _ if split_x.is_some() => return Err(RunoutError::AboveSplit { level, x_m: x, split_x_m: start }),
                    _ => return Err(RunoutError::SteeperThanThePath { level, alpha_deg }),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::beta::{find_beta, BetaParams};

    /// A 30 degree slope onto a flat: every line of sight from the top is
    /// at most 30 degrees, so a 50 degree alpha meets the terrain nowhere
    /// below the top, and the error says so in those words, not in a split
    /// point's that was never given.
    #[test]
    fn an_alpha_steeper_than_the_path_is_said_as_such() {
        let t30 = 30f64.to_radians().tan();
        let profile = Profile::along_x(|x| 1000.0 - t30 * x.min(1000.0), 2000.0, 10.0);
        let beta = find_beta(&profile, &BetaParams::default(), None).unwrap();
        let steep = Regression { k1: 0.0, k2: 0.0, k3: 0.0, k4: 50.0, sd: 1.0 };
        let e = steep.runout(&profile, &beta, 50.0, 0, None).unwrap_err();
        assert!(matches!(e, RunoutError::SteeperThanThePath { alpha_deg, .. } if alpha_deg == 50.0), "{e}");
        assert!(e.to_string().contains("steeper than every line of sight from the top"), "{e}");
        let e = steep.runout(&profile, &beta, 50.0, 0, Some(500.0)).unwrap_err();
        assert!(matches!(e, RunoutError::AboveSplit { .. }), "{e}");
        // A gentler alpha meets the flat where the line of sight falls to it:
        // tan(alpha) = 577.35 / x.
        let r = steep.runout(&profile, &beta, 20.0, 0, None).unwrap();
        let x = 1000.0 * t30 / 20f64.to_radians().tan();
        assert!((r.x_m - x).abs() < 1e-6, "{} vs {x}", r.x_m);
    }
}
