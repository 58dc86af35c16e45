//! Run-out from the Gumbel run-out-ratio distribution (docs/science.md section 2).

use super::{Level, Runout, RunoutError};
use crate::science::beta::BetaPoint;
use crate::science::profile::Profile;

/// The non-exceedance probabilities a Gumbel run uses where none are given.
pub const DEFAULT_PROBABILITIES: [f64; 5] = [0.5, 0.8, 0.9, 0.95, 0.99];

/// Gumbel (extreme value type I) distribution of the run-out ratio.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gumbel {
    /// Location u.
    pub u: f64,
    /// Scale b.
    pub b: f64,
}

/// The span of location u a range may have: every published range (u 0.08
/// to 0.37, b 0.07 to 0.21 in the paper's regions) lies well inside, and a
/// fit outside it is no run-out-ratio distribution of real avalanches
/// (docs/guide.md, "Gumbel ranges").
pub const U_SPAN: (f64, f64) = (-0.1, 1.0);
/// The span of scale b (above 0).
pub const B_SPAN: (f64, f64) = (0.0, 0.5);

impl Gumbel {
    /// Whether u and b lie within `U_SPAN` and `B_SPAN` (b above the
    /// lower end); if not, which does and by how much, in words.
    ///
    /// ```
    /// use runout::science::runout::gumbel::Gumbel;
    /// assert!(Gumbel { u: 0.14, b: 0.08 }.plausible().is_ok());
    /// let e = Gumbel { u: -0.5, b: 0.07 }.plausible().unwrap_err();
    /// assert_eq!(e, "u = -0.5 lies outside the span -0.1 to 1 a Gumbel range of run-out ratios may have");
    /// assert!(Gumbel { u: 0.1, b: 0.0 }.plausible().is_err());
    /// assert!(Gumbel { u: f64::NAN, b: 0.1 }.plausible().is_err());
    /// ```
    pub fn plausible(&self) -> Result<(), String> {
        use crate::science::numbers::shown;
        let outside = |name: &str, v: f64, (lo, hi): (f64, f64)| {
            format!(
                "{name} = {} lies outside the span {} to {} a Gumbel range of run-out ratios may have",
                shown(v),
                shown(lo),
                shown(hi)
            )
        };
        if !(self.u >= U_SPAN.0 && self.u <= U_SPAN.1) {
            return Err(outside("u", self.u, U_SPAN));
        }
        if !(self.b > B_SPAN.0 && self.b <= B_SPAN.1) {
            return Err(outside("b", self.b, B_SPAN));
        }
        Ok(())
    }

    /// F(x) = exp(-exp(-(x - u) / b))  (eq. 2, corrected).
    pub fn cdf(&self, x: f64) -> f64 {
        (-(-(x - self.u) / self.b).exp()).exp()
    }

    /// x_p = u - b ln(-ln p)  (eq. 3).
    pub fn quantile(&self, p: f64) -> f64 {
        self.u - self.b * (-p.ln()).ln()
    }

    /// The run-out point for non-exceedance probability p:
    /// X_p = X_beta (1 + x_p) on the profile.
    pub fn runout(
        &self,
        profile: &Profile,
        beta: &BetaPoint,
        p: f64,
        split_x: Option<f64>,
    ) -> Result<Runout, RunoutError> {
        let level = Level::P(p);
        let x = beta.x * (1.0 + self.quantile(p));
        if x > profile.x_end() + 1e-9 {
            return Err(RunoutError::PastEnd {
                level,
                missing_m: x - profile.x_end(),
                extension_m: profile.x_end() - profile.x_drawn_end,
            });
        }
        if let Some(sx) = split_x {
            if x < sx {
                return Err(RunoutError::AboveSplit { level, x_m: x, split_x_m: sx });
            }
        }
        Ok(Runout::at(profile, beta, level, x).expect("x lies on the profile"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_inverts_cdf() {
        let g = Gumbel { u: 0.14, b: 0.08 };
        for p in [0.01, 0.5, 0.8, 0.9, 0.95, 0.99] {
            assert!((g.cdf(g.quantile(p)) - p).abs() < 1e-12);
        }
        // The paper: x_0.99 = u + 4.6 b.
        assert!((g.quantile(0.99) - (0.14 + 4.6 * 0.08)).abs() < 0.001);
    }
}
