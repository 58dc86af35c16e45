//! A run's science settings: the speed model's, the zones' breaks and
//! bound, the beta point's rule, and the run-out model with its words.

use crate::science::beta::BetaParams;
use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::regression::{Regression, SD_LEVELS};
use crate::science::runout::{Level, RISE_TOLERANCE_M};
use crate::science::speed;
use crate::science::zones::{self, Classes};

/// The speed model's settings for a run (docs/science.md section 4); None takes
/// Table I's value for the path's beta.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedConfig {
    pub mu0: Option<f64>,
    pub n: Option<f64>,
    /// D_air of the maximum-drag bound (1/m).
    pub d_air: f64,
    /// Add the centripetal drag mu_bar / r of the fitted parabola.
    pub centripetal: bool,
}

impl Default for SpeedConfig {
    fn default() -> Self {
        SpeedConfig { mu0: None, n: None, d_air: speed::D_AIR_MAX, centripetal: false }
    }
}

/// Which speed bound the zones map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// No air drag: the design (upper) bound.
    Design,
    /// Maximum air drag: the lower bound.
    Drag,
}

impl Bound {
    pub fn name(self) -> &'static str {
        match self {
            Bound::Design => "no-drag",
            Bound::Drag => "max-drag",
        }
    }
}

/// Zone classes of a run (docs/science.md section 5).
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneConfig {
    pub speed: Classes,
    pub pressure: Classes,
    /// Flow density of the impact pressure (kg/m^3).
    pub rho: f64,
    pub bound: Bound,
}

impl Default for ZoneConfig {
    fn default() -> Self {
        ZoneConfig {
            speed: Classes::speed(&zones::SPEED_BREAKS_MS),
            pressure: Classes::pressure(&zones::PRESSURE_BREAKS_KPA, zones::SNOW_DENSITY_KG_M3),
            rho: zones::SNOW_DENSITY_KG_M3,
            bound: Bound::Design,
        }
    }
}

/// Everything the science of one path needs besides its profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub beta: BetaParams,
    pub model: RunoutModel,
    pub speed: SpeedConfig,
    pub zones: ZoneConfig,
    /// How far a run-out point beyond the beta point may lie above it
    /// before the scenario is outside the model (m; `OutsideModel`).
    pub rise_tolerance_m: f64,
}

impl Config {
    /// The defaults of `runout run` with this model.
    pub fn with_model(model: RunoutModel) -> Config {
        Config {
            beta: BetaParams::default(),
            model,
            speed: SpeedConfig::default(),
            zones: ZoneConfig::default(),
            rise_tolerance_m: RISE_TOLERANCE_M,
        }
    }
}

/// The run-out model of a run (docs/science.md sections 2 and 3).
#[derive(Debug, Clone, PartialEq)]
pub enum RunoutModel {
    /// `resampled`: the bootstrap's fits of a fitted range (empty for a
    /// preset), from which each run-out's band is taken.
    Gumbel {
        name: String,
        distribution: Gumbel,
        probabilities: Vec<f64>,
        resampled: Vec<Gumbel>,
    },
    Regression {
        name: String,
        coefficients: Regression,
    },
}

impl RunoutModel {
    pub fn name(&self) -> &str {
        match self {
            RunoutModel::Gumbel { .. } => crate::science::ranges::GUMBEL_MODEL,
            RunoutModel::Regression { name, .. } => name,
        }
    }

    /// The range's name: the preset or regression set, "custom" for a
    /// given u and b, "fitted" for a fit file, or the name a region gave.
    pub fn range_name(&self) -> &str {
        match self {
            RunoutModel::Gumbel { name, .. } | RunoutModel::Regression { name, .. } => name,
        }
    }

    /// The model in words, with its parameters and where they come from.
    ///
    /// ```
    /// use runout::science::analysis::RunoutModel;
    /// use runout::science::runout::gumbel::Gumbel;
    /// let m = RunoutModel::Gumbel { name: "western-norway".into(), distribution: Gumbel { u: 0.14, b: 0.08 }, probabilities: vec![0.9], resampled: vec![] };
    /// assert_eq!(m.describe(), "Gumbel run-out ratio, range western-norway (u = 0.14, b = 0.08)");
    /// // A fitted range to the three decimals a range's u and b carry.
    /// let f = RunoutModel::Gumbel { name: "fitted".into(), distribution: Gumbel { u: 0.202344301938594, b: 0.0902152143143819 }, probabilities: vec![0.9], resampled: vec![] };
    /// assert_eq!(f.describe(), "Gumbel run-out ratio, range fitted (u = 0.202, b = 0.09)");
    /// ```
    pub fn describe(&self) -> String {
        use crate::science::numbers::shown;
        // u and b of the paper's ranges have two decimals; a fit's third
        // is within its sampling error.
        let digits = |v: f64| shown((v * 1e3).round() / 1e3);
        match self {
            RunoutModel::Gumbel { name, distribution, .. } => format!(
                "Gumbel run-out ratio, range {name} (u = {}, b = {})",
                digits(distribution.u),
                digits(distribution.b)
            ),
            RunoutModel::Regression { name, coefficients } => {
                format!("alpha-beta regression {name}: {}", coefficients.formula())
            }
        }
    }

    /// The scenarios the model asks for, in output order.
    pub fn levels(&self) -> Vec<Level> {
        match self {
            RunoutModel::Gumbel { probabilities, .. } => probabilities.iter().map(|&p| Level::P(p)).collect(),
            RunoutModel::Regression { .. } => SD_LEVELS.iter().map(|&j| Level::Sd(j)).collect(),
        }
    }
}
