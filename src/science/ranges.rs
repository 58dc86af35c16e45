//! Published parameter sets: Gumbel run-out-ratio ranges (docs/science.md section 2)
//! and alpha-beta regression sets (section 3), each with its source.

use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::regression::Regression;

pub struct RangePreset {
    pub name: &'static str,
    pub gumbel: Gumbel,
    pub source: &'static str,
}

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

/// The `runout ranges` listing.
pub fn describe() -> String {
    let mut s = String::from("Gumbel run-out-ratio ranges (--model gumbel --range NAME), x_p = u - b ln(-ln p):\n");
    for r in RANGES {
        s += &format!("  {:<18} u = {:<6} b = {:<6} {}\n", r.name, r.gumbel.u, r.gumbel.b, r.source);
    }
    s += "\nAlpha-beta regressions (--model NAME), alpha = k1 beta + k2 z'' + k3 H0 + k4 (+ j SD), degrees:\n";
    for r in REGRESSIONS {
        let c = r.coefficients;
        s += &format!(
            "  {:<18} k1 = {:<6} k2 = {:<6} k3 = {:<7} k4 = {:<6} SD = {:<5} {}\n",
            r.name, c.k1, c.k2, c.k3, c.k4, c.sd, r.source
        );
    }
    s += "\nEach name here, or a fit.json of `runout fit`, may be the `range` of a region (--ranges) or of a path.\n";
    s
}

/// The presets and sets as JSON (`runout ranges --json`), for programs
/// that offer them as choices (the QGIS plugin): each with its `model`
/// and, for a Gumbel range, its `range`.
pub fn describe_json() -> serde_json::Value {
    let mut v: Vec<serde_json::Value> = RANGES
        .iter()
        .map(|r| {
            serde_json::json!({
                "kind": "gumbel", "model": "gumbel", "range": r.name, "u": r.gumbel.u, "b": r.gumbel.b,
                "source": r.source,
            })
        })
        .collect();
    v.extend(REGRESSIONS.iter().map(|r| {
        let c = r.coefficients;
        serde_json::json!({
            "kind": "regression", "model": r.name, "k1": c.k1, "k2": c.k2, "k3": c.k3, "k4": c.k4, "sd": c.sd,
            "source": r.source,
        })
    }));
    serde_json::Value::Array(v)
}
