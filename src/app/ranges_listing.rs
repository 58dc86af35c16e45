//! The `runout ranges` listing: the Gumbel range presets and the
//! alpha-beta regression sets of the science, with the flags that name them.

use crate::science::ranges::{RANGES, REGRESSIONS};

/// The `runout ranges` listing.
pub fn text() -> String {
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
pub fn json() -> serde_json::Value {
    let mut v: Vec<serde_json::Value> = RANGES
        .iter()
        .map(|r| {
            serde_json::json!({
                "kind": "gumbel", "model": crate::science::ranges::GUMBEL_MODEL, "range": r.name, "u": r.gumbel.u, "b": r.gumbel.b,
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

#[cfg(test)]
mod tests {
    use crate::app::settings::ModelName;
    use clap::ValueEnum;

    /// `--model`'s values are the science's model names: the Gumbel ratio,
    /// each regression set, the fitted regression; and the job file reads
    /// the same names.
    #[test]
    fn the_models_values_are_the_sciences_names() {
        let values: Vec<String> =
            ModelName::value_variants().iter().map(|m| m.to_possible_value().unwrap().get_name().to_string()).collect();
        let mut expected = vec!["gumbel".to_string()];
        expected.extend(crate::science::ranges::REGRESSIONS.iter().map(|r| r.name.to_string()));
        expected.push("ab-fit".into());
        assert_eq!(values, expected);
        for v in &values {
            let m: ModelName = serde_json::from_value(serde_json::json!(v)).unwrap();
            assert_eq!(m.name(), v);
            assert_eq!(serde_json::to_value(m).unwrap(), serde_json::json!(v));
        }
        let e = serde_json::from_value::<ModelName>(serde_json::json!("ab-swiss")).unwrap_err().to_string();
        assert!(e.contains("unknown model 'ab-swiss': one of gumbel, ab-norway"), "{e}");
    }

    /// Each preset and set is listed once, with the flags that name it.
    #[test]
    fn the_listing_names_every_preset_and_set() {
        let text = super::text();
        let json = super::json();
        for r in crate::science::ranges::RANGES {
            assert!(text.contains(r.name));
        }
        for r in crate::science::ranges::REGRESSIONS {
            assert!(text.contains(r.name));
            assert!(json.as_array().unwrap().iter().any(|v| v["model"] == r.name));
        }
        assert!(text.contains("--model gumbel --range NAME"));
    }
}
