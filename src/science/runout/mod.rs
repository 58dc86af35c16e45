//! Run-out models: from a profile and its beta point to run-out points
//! (docs/science.md sections 2 and 3).

pub mod gumbel;
pub mod regression;

use crate::science::beta::BetaPoint;
use crate::science::profile::Profile;

/// Which level of a model a run-out belongs to.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Level {
    /// Non-exceedance probability of the Gumbel model.
    P(f64),
    /// Standard deviations off the regression line (0, -1, -2, +1).
    Sd(i32),
    /// An extreme run-out seen in the field (for fitting a range).
    Observed,
}

impl Level {
    /// The scenario's short name on maps and in tables: `p=0.99`, `-1 SD`.
    ///
    /// ```
    /// use runout::science::runout::Level;
    /// assert_eq!(Level::P(0.99).label(), "p=0.99");
    /// assert_eq!(Level::Sd(-1).label(), "-1 SD");
    /// assert_eq!(Level::Sd(0).label(), "0 SD");
    /// assert_eq!(Level::Sd(1).label(), "+1 SD");
    /// ```
    pub fn label(self) -> String {
        match self {
            Level::P(p) => format!("p={}", crate::science::numbers::shown(p)),
            Level::Sd(0) => "0 SD".into(),
            Level::Sd(j) => format!("{j:+} SD"),
            Level::Observed => "observed".into(),
        }
    }

    /// What the scenario means, in words, for a map's legend.
    ///
    /// ```
    /// use runout::science::runout::Level;
    /// assert_eq!(
    ///     Level::P(0.9).meaning(),
    ///     "p=0.9: a run-out ratio that 90 % of the range's extreme run-outs do not pass"
    /// );
    /// assert_eq!(Level::Sd(-1).meaning(), "-1 SD: alpha 1 standard deviation below the regression's line (farther)");
    /// ```
    pub fn meaning(self) -> String {
        let words = match self {
            Level::P(p) => format!(
                "a run-out ratio that {} % of the range's extreme run-outs do not pass",
                crate::science::numbers::shown((p * 1e6).round() / 1e4)
            ),
            Level::Sd(0) => "alpha on the regression's line (its mean)".into(),
            Level::Sd(j) => format!(
                "alpha {} standard deviation{} {} the regression's line ({})",
                j.abs(),
                if j.abs() == 1 { "" } else { "s" },
                if j < 0 { "below" } else { "above" },
                if j < 0 { "farther" } else { "shorter" }
            ),
            Level::Observed => "the observed run-out".into(),
        };
        format!("{}: {words}", self.label())
    }

    /// Orders scenarios from the shortest run-out to the longest: a higher p
    /// reaches farther (docs/science.md section 2), and so does a lower alpha, that
    /// is fewer SD (section 3).
    fn extremeness(self) -> f64 {
        match self {
            Level::P(p) => p,
            Level::Sd(j) => -(j as f64),
            Level::Observed => f64::INFINITY,
        }
    }
}

/// Each level's rank among `levels`, 1 for the shortest run-out up to
/// `levels.len()` for the most extreme; levels keep their input order.
///
/// ```
/// use runout::science::runout::{ranks, Level};
/// let sd = [Level::Sd(0), Level::Sd(-1), Level::Sd(-2), Level::Sd(1)];
/// assert_eq!(ranks(&sd), vec![2, 3, 4, 1]);
/// assert_eq!(ranks(&[Level::P(0.99), Level::P(0.5)]), vec![2, 1]);
/// ```
pub fn ranks(levels: &[Level]) -> Vec<usize> {
    levels.iter().map(|l| 1 + levels.iter().filter(|m| m.extremeness() < l.extremeness()).count()).collect()
}

/// The most extreme of `levels` (the longest run-out).
pub fn most_extreme(levels: &[Level]) -> Option<Level> {
    levels.iter().copied().max_by(|a, b| a.extremeness().total_cmp(&b.extremeness()))
}

/// A run-out point on a profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Runout {
    pub level: Level,
    /// Run-out ratio dx / X_beta.
    pub ratio: f64,
    /// Horizontal reach beyond the beta point (m); negative above it.
    pub dx_m: f64,
    /// Horizontal distance of the run-out point from the top, X_p (m).
    pub x_m: f64,
    /// Slope distance from the top to the run-out point, S0 (m).
    pub s0_m: f64,
    pub alpha_deg: f64,
    /// Mean slope between beta and run-out point; None when they coincide.
    pub delta_deg: Option<f64>,
    pub z_m: f64,
    /// Where the run-out lies at the two ends of x_p's 95 % interval,
    /// `X_beta (1 + x_p,low)` and `X_beta (1 + x_p,high)` (m from the top;
    /// docs/science.md section 2): a Gumbel range fitted with a bootstrap.
    pub band: Option<Band>,
}

/// Horizontal distances from the top of the run-out at the ends of x_p's
/// interval; they may lie past the end of the profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Band {
    pub x_low_m: f64,
    pub x_high_m: f64,
}

impl Runout {
    /// The run-out at horizontal distance `x` on the profile: alpha, delta
    /// and the ratio follow from the geometry (docs/science.md section 2).
    pub fn at(profile: &Profile, beta: &BetaPoint, level: Level, x: f64) -> Option<Runout> {
        let z = profile.z_at(x)?;
        let dx = x - beta.x;
        let delta_deg = (dx.abs() > 1e-9).then(|| ((beta.z - z) / dx).atan().to_degrees());
        Some(Runout {
            level,
            ratio: dx / beta.x,
            dx_m: dx,
            x_m: x,
            s0_m: profile.s_at(x)?,
            alpha_deg: ((profile.z_top() - z) / x).atan().to_degrees(),
            delta_deg,
            z_m: z,
            band: None,
        })
    }
}

/// How far a run-out point may lie above the beta point before it is
/// outside the model (m): the noise of a flat valley floor
/// (docs/science.md section 2, "Where the model stops").
pub const RISE_TOLERANCE_M: f64 = 10.0;

/// A run-out point that lies beyond the beta point and higher than it by
/// more than the tolerance: the avalanche would have crossed the valley
/// floor and climbed its far side, which the run-out ratios of a range (or
/// a regression's alpha) do not describe (docs/science.md section 2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OutsideModel {
    /// z(X_p) - z_beta (m), more than `tolerance_m`.
    pub rise_m: f64,
    pub tolerance_m: f64,
}

impl OutsideModel {
    /// The run-out's place against the model's domain: None where it stands
    /// (below the beta point, above it on the track, or within the
    /// tolerance of the beta point's height).
    ///
    /// ```
    /// use runout::science::runout::OutsideModel;
    /// // 72 m above the beta point, 150 m beyond it: outside.
    /// let o = OutsideModel::of(150.0, 1315.0, 1243.0, 10.0).unwrap();
    /// assert_eq!((o.rise_m, o.tolerance_m), (72.0, 10.0));
    /// // 8 m up a flat floor: within the tolerance.
    /// assert_eq!(OutsideModel::of(150.0, 1251.0, 1243.0, 10.0), None);
    /// // Above the beta point on the track (x_p < 0): the model's own case.
    /// assert_eq!(OutsideModel::of(-40.0, 1300.0, 1243.0, 10.0), None);
    /// ```
    pub fn of(dx_m: f64, z_runout_m: f64, z_beta_m: f64, tolerance_m: f64) -> Option<OutsideModel> {
        let rise_m = z_runout_m - z_beta_m;
        // Only beyond the beta point: a run-out above it on the track (a
        // negative run-out ratio) is higher by the track's own fall.
        (dx_m > 0.0 && rise_m > tolerance_m).then_some(OutsideModel { rise_m, tolerance_m })
    }
}

impl std::fmt::Display for OutsideModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "outside the model: the run-out point lies {:.0} m above the beta point (more than the {} m tolerance), up the far side of the valley; its speeds and pressures rest on that stop",
            self.rise_m,
            crate::science::numbers::shown(self.tolerance_m)
        )
    }
}

/// A run-out level that could not be placed on the profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum RunoutError {
    /// `extension_m`: how far `--extend-runout` took the profile past the
    /// drawn end (0 without it).
    PastEnd {
        level: Level,
        missing_m: f64,
        extension_m: f64,
    },
    AboveSplit {
        level: Level,
        x_m: f64,
        split_x_m: f64,
    },
    /// Without a split point: alpha is steeper than every line of sight
    /// from the top.
    SteeperThanThePath {
        level: Level,
        alpha_deg: f64,
    },
    NoCrossing {
        level: Level,
        alpha_deg: f64,
    },
}

impl std::fmt::Display for Level {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Level::P(p) => write!(f, "p = {}", crate::science::numbers::shown(*p)),
            Level::Sd(j) => write!(f, "alpha {j:+} SD"),
            Level::Observed => write!(f, "observed run-out"),
        }
    }
}

impl std::error::Error for RunoutError {}

impl std::fmt::Display for RunoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunoutError::PastEnd { level, missing_m, extension_m } if *extension_m > 0.0 => write!(
                f,
                "{level}: run-out lies {missing_m:.0} m past the end of the path and its {extension_m:.0} m extension (as far as the DEM has elevations): extend the path into the run-out zone"
            ),
            RunoutError::PastEnd { level, missing_m, .. } => write!(
                f,
                "{level}: run-out lies {missing_m:.0} m past the end of the path: extend the path into the run-out zone (or give --extend-runout)"
            ),
            RunoutError::AboveSplit { level, x_m, split_x_m } => write!(
                f,
                "{level}: run-out at {x_m:.0} m lies above the split point at {split_x_m:.0} m"
            ),
            RunoutError::SteeperThanThePath { level, alpha_deg } => write!(
                f,
                "{level}: alpha = {alpha_deg:.2} degrees is steeper than every line of sight from the top of the path: no run-out lies on it (check the regression's coefficients)"
            ),
            RunoutError::NoCrossing { level, alpha_deg } => write!(
                f,
                "{level}: the line from the top at alpha = {alpha_deg:.2} degrees never meets the terrain before the end of the path: extend the path into the run-out zone (or give --extend-runout)"
            ),
        }
    }
}
