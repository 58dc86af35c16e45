//! Published parameter sets: Gumbel run-out-ratio ranges (docs/science.md section 2)
//! and alpha-beta regression sets (section 3), each with its source.

use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::regression::Regression;

pub struct RangePreset {
    pub name: &'static str,
    pub gumbel: Gumbel,
    pub source: &'static str,
}

#[derive(Debug)]
pub struct RegressionSet {
    /// The `--model` value that selects it.
    pub name: &'static str,
    pub coefficients: Regression,
    pub source: &'static str,
}

/// The Gumbel range a run takes where none is named: the paper's.
pub const DEFAULT_RANGE: &str = "western-norway";

pub const RANGES: &[RangePreset] = &[RangePreset {
    name: "western-norway",
    gumbel: Gumbel { u: 0.14, b: 0.08 },
    source: "McClung (1990), A model for scaling avalanche speeds, J. Glaciol.: Weibull plotting positions on the western Norway paths of McClung and Lied (1987)",
}];

pub const REGRESSIONS: &[RegressionSet] = &[
    RegressionSet {
        name: "ab-norway",
        coefficients: Regression { k1: 0.96, k2: 0.0, k3: 0.0, k4: -1.4, sd: 2.3 },
        source: "Lied and Bakkehoi (1980); Bakkehoi, Domaas and Lied (1983)",
    },
    RegressionSet {
        name: "ab-austria",
        coefficients: Regression { k1: 1.05, k2: -3130.0, k3: 0.0, k4: -2.38, sd: 1.25 },
        source: "Austrian standard set, as used by AvaFrame com2AB",
    },
    RegressionSet {
        name: "ab-austria-small",
        coefficients: Regression { k1: 0.933, k2: 0.0, k3: 0.0088, k4: -5.02, sd: 2.36 },
        source: "Austrian set for small avalanches, as used by AvaFrame com2AB",
    },
];

pub fn range(name: &str) -> Option<&'static RangePreset> {
    RANGES.iter().find(|r| r.name == name)
}

pub fn regression(name: &str) -> Option<&'static RegressionSet> {
    REGRESSIONS.iter().find(|r| r.name == name)
}

/// The run-out models a run may name (`--model`): the Gumbel run-out
/// ratio, each alpha-beta regression set above, and the regression a fit
/// file holds. Their names are [`ModelChoice::name`]; the command line's
/// `--model` values and the job file's `model` are read from here.
#[derive(Debug, Clone, Copy)]
pub enum ModelChoice {
    /// The Gumbel run-out ratio of a range (the paper's method), per p.
    Gumbel,
    /// A published regression set.
    Regression(&'static RegressionSet),
    /// The regression `runout fit` wrote into a fit file.
    FittedRegression,
}

/// The name of the Gumbel model.
pub const GUMBEL_MODEL: &str = "gumbel";
/// The name of the fitted regression (`--model ab-fit --fit FILE`).
pub const FITTED_REGRESSION: &str = "ab-fit";
/// The range's name where u and b are given rather than a preset.
pub const GIVEN_RANGE: &str = "custom";
/// The range's name where a fit file gives u and b.
pub const FITTED_RANGE: &str = "fitted";

impl ModelChoice {
    /// Every model, in the order `--help` lists them.
    pub fn all() -> Vec<ModelChoice> {
        let mut all = vec![ModelChoice::Gumbel];
        all.extend(REGRESSIONS.iter().map(ModelChoice::Regression));
        all.push(ModelChoice::FittedRegression);
        all
    }

    /// `gumbel`, `ab-norway`, ..., `ab-fit`.
    pub fn name(self) -> &'static str {
        match self {
            ModelChoice::Gumbel => GUMBEL_MODEL,
            ModelChoice::Regression(set) => set.name,
            ModelChoice::FittedRegression => FITTED_REGRESSION,
        }
    }

    /// The model of that name.
    ///
    /// ```
    /// use runout::science::ranges::ModelChoice;
    /// assert_eq!(ModelChoice::named("ab-austria").unwrap().name(), "ab-austria");
    /// assert!(ModelChoice::named("ab-swiss").is_none());
    /// ```
    pub fn named(name: &str) -> Option<ModelChoice> {
        ModelChoice::all().into_iter().find(|m| m.name() == name)
    }

    /// What the model is, in words.
    pub fn words(self) -> String {
        match self {
            ModelChoice::Gumbel => "Gumbel run-out ratio (the paper's method), per probability p".into(),
            ModelChoice::Regression(set) => format!("alpha-beta regression: {}", set.source),
            ModelChoice::FittedRegression => {
                "the regression fitted by `runout fit`, from the file given with --fit".into()
            }
        }
    }
}

impl PartialEq for ModelChoice {
    fn eq(&self, other: &ModelChoice) -> bool {
        self.name() == other.name()
    }
}

impl Eq for ModelChoice {}
