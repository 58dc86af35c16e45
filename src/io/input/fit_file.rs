//! fit.json: the range `runout fit` calibrated, read back by `runout run
//! --fit`. Every value the run uses is checked on reading.

use crate::io::input::{bad_input, Input, InputError};
use crate::science::calibration;
use crate::science::runout::gumbel::Gumbel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The fitted range, as written to fit.json and read back by `runout run --fit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitFile {
    pub gumbel: GumbelSummary,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gumbel_mle: Option<Gumbel>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goodness_of_fit: Option<calibration::GoodnessOfFit>,
    pub regression: RegressionSummary,
    pub inputs: BTreeMap<String, String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GumbelSummary {
    pub u: f64,
    pub b: f64,
    pub n: usize,
    pub r: f64,
    pub method: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegressionSummary {
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    pub sd: f64,
    pub r: f64,
    pub n: usize,
    pub with_zpp: bool,
}

impl FitFile {
    /// Reads a fit.json, checking each value `runout run` uses: a missing
    /// or non-finite one is named.
    pub fn read(path: &std::path::Path) -> Result<FitFile, InputError> {
        let name = path.display().to_string();
        let bad = |problem: String| bad_input(Input::FitFile, &name, problem);
        let text = std::fs::read_to_string(path).map_err(|e| {
            bad(if e.kind() == std::io::ErrorKind::NotFound {
                "no such file".into()
            } else {
                format!("cannot be read: {}", crate::io::words::io_words(&e))
            })
        })?;
        let json: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| bad(format!("is not JSON ({e}): give a fit.json from `runout fit`")))?;
        for (key, positive) in [
            ("gumbel.u", false),
            ("gumbel.b", true),
            ("regression.k1", false),
            ("regression.k2", false),
            ("regression.k3", false),
            ("regression.k4", false),
            ("regression.sd", false),
        ] {
            let v = key.split('.').try_fold(&json, |j, k| j.get(k));
            match v.map(|v| v.as_f64()) {
                None => return Err(bad(format!("has no {key}: give a fit.json from `runout fit`"))),
                Some(None) => return Err(bad(format!("{key} = {} is not a number", v.unwrap()))),
                Some(Some(x)) if !x.is_finite() || (positive && x <= 0.0) || (key == "regression.sd" && x < 0.0) => {
                    return Err(bad(format!("{key} = {x} is out of range")))
                }
                _ => {}
            }
        }
        serde_json::from_value(json).map_err(|e| bad(format!("is not a fit.json written by `runout fit`: {e}")))
    }

    pub fn gumbel_distribution(&self) -> Gumbel {
        Gumbel { u: self.gumbel.u, b: self.gumbel.b }
    }
}

