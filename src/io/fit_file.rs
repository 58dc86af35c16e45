//! fit.json: the range `runout fit` calibrated, written here and read
//! back here by `runout run --fit`. Every value the run uses is checked on
//! reading.

use crate::io::input::small_file::{read_small, FIT_FILE_LIMIT};
use crate::io::input::{bad_input, Input, InputError};
use crate::io::output::error::WriteError;
use crate::science::calibration;
use crate::science::runout::gumbel::Gumbel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The file's name in the fit's output folder.
pub const FIT_JSON: &str = "fit.json";

/// The fitted range, as written to fit.json and read back by `runout run --fit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitFile {
    pub gumbel: GumbelSummary,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gumbel_mle: Option<Gumbel>,
    /// How sure the least-squares fit is: 95 % percentile-bootstrap
    /// intervals of u, b and x_p (docs/science.md section 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gumbel_bootstrap: Option<calibration::Bootstrap>,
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

/// The alpha-beta regression fitted on the same paths. Where it is
/// degenerate (every beta alike, R below 0.3, alpha falling with beta) it
/// is kept with what statistics it has, and `unusable` says why: the
/// Gumbel range beside it still holds. A statistic that cannot be computed
/// is written as null.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegressionSummary {
    #[serde(with = "nan_as_null")]
    pub k1: f64,
    #[serde(with = "nan_as_null")]
    pub k2: f64,
    #[serde(with = "nan_as_null")]
    pub k3: f64,
    #[serde(with = "nan_as_null")]
    pub k4: f64,
    #[serde(with = "nan_as_null")]
    pub sd: f64,
    #[serde(with = "nan_as_null")]
    pub r: f64,
    pub n: usize,
    pub with_zpp: bool,
    /// Why the regression cannot be used, in words; absent where it can.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unusable: Option<String>,
}

/// JSON has no NaN: a statistic that could not be computed is null.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

impl FitFile {
    /// Reads a fit.json, checking each value `runout run` uses: a missing
    /// or non-finite one is named.
    pub fn read(path: &std::path::Path) -> Result<FitFile, InputError> {
        let name = path.display().to_string();
        let bad = |problem: String| bad_input(Input::FitFile, &name, problem);
        let text = read_small(path, FIT_FILE_LIMIT).map_err(bad)?;
        let mut json: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| bad(format!("is not JSON ({e}): give a fit.json from `runout fit`")))?;
        // A file with a Gumbel range and no regression serves a Gumbel run;
        // a regression run is told it has none.
        if let Some(o) = json.as_object_mut().filter(|o| !o.contains_key("regression")) {
            o.insert(
                "regression".into(),
                serde_json::json!({"k1": null, "k2": null, "k3": null, "k4": null, "sd": null, "r": null, "n": 0, "with_zpp": false, "unusable": "the file holds no regression"}),
            );
        }
        if let Some(o) = json.as_object_mut().filter(|o| !o.contains_key("inputs")) {
            o.insert("inputs".into(), serde_json::json!({}));
        }
        // An unusable regression is kept for the record: its values are
        // checked only where it is used (`--model ab-fit`, `usable`).
        let regression_unusable = json.pointer("/regression/unusable").is_some_and(|v| v.is_string());
        for (key, positive) in [
            ("gumbel.u", false),
            ("gumbel.b", true),
            ("regression.k1", false),
            ("regression.k2", false),
            ("regression.k3", false),
            ("regression.k4", false),
            ("regression.sd", false),
        ] {
            if regression_unusable && key.starts_with("regression.") {
                continue;
            }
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
        let file: FitFile =
            serde_json::from_value(json).map_err(|e| bad(format!("is not a fit.json written by `runout fit`: {e}")))?;
        if file.regression.unusable.is_none() {
            let r = &file.regression;
            // Far wider than any published set (docs/science.md section 3):
            // values outside are no alpha-beta regression.
            for (key, v, lo, hi) in [
                ("regression.k1", r.k1, 0.0, 2.0),
                ("regression.k2", r.k2, -1e5, 1e5),
                ("regression.k3", r.k3, -1.0, 1.0),
                ("regression.k4", r.k4, -45.0, 45.0),
                ("regression.sd", r.sd, 0.0, 15.0),
            ] {
                if !(v > lo || (v == lo && key != "regression.k1")) || v > hi {
                    return Err(bad(format!(
                        "{key} = {v} is out of range for an alpha-beta regression ({lo} to {hi}): give a fit.json from `runout fit`"
                    )));
                }
            }
        }
        Ok(file)
    }

    /// Writes the file as `runout fit` leaves it: pretty JSON, a newline
    /// at the end.
    pub fn write(&self, path: &std::path::Path) -> Result<(), WriteError> {
        let json = serde_json::to_string_pretty(self).map_err(|e| WriteError::Content(e.to_string()))? + "\n";
        Ok(std::fs::write(path, json)?)
    }

    /// The regression, where it can be used; else why not, in words.
    pub fn usable_regression(&self) -> Result<&RegressionSummary, String> {
        match &self.regression.unusable {
            Some(why) => Err(format!("its alpha-beta regression is unusable ({why}): use --model gumbel with this fit, or a regression set (`runout ranges`)")),
            None => Ok(&self.regression),
        }
    }

    pub fn gumbel_distribution(&self) -> Gumbel {
        Gumbel { u: self.gumbel.u, b: self.gumbel.b }
    }
}
