//! Every default of `runout run` and `runout fit` with a value, each with
//! one owner: the science's constants for the model's own parameters (the
//! beta point's angle, the zones' breaks, the range, the probabilities),
//! this module's for the run's (folders, widths, threads). The settings
//! (app/inputs.rs, app/job.rs, app/fit.rs) read these constants; the
//! help's `[default: ...]` is checked against [`TABLE`] (a test below);
//! `runout defaults --json` prints it, so that the QGIS plugin builds its
//! parameters' defaults and labels from the binary and holds none.

use crate::science::{beta, ranges, runout, speed, zones};

/// The farthest a split point may lie from its path (m).
pub const SPLIT_MAX_DIST_M: f64 = 100.0;
/// The output folder.
pub const OUT_DIR: &str = "out";
/// The attribute naming each path.
pub const ID_FIELD: &str = "id";
/// The profile step (m), or the DEM's cell where larger (`PROFILE_STEP_RULE`).
pub const PROFILE_STEP_M: f64 = 10.0;
pub const PROFILE_STEP_RULE: &str = "or the DEM cell size where larger";
/// The run-out model.
pub const MODEL: &str = ranges::GUMBEL_MODEL;
/// The length of each run-out line across the path (m).
pub const LINE_WIDTH_M: f64 = 200.0;
/// How far a path is continued past its drawn end (m).
pub const EXTEND_RUNOUT_M: f64 = 0.0;
/// Worker threads: 0 for one per core.
pub const THREADS: usize = 0;
/// The most of the DEM a run holds at once (MB).
pub const CACHE_MB: usize = 256;
/// The flow length of the drag's flow-depth form (m).
pub const FLOW_LENGTH_M: f64 = 100.0;
/// The speed bound the zones map.
pub const ZONE_BOUND: &str = "no-drag";
/// `runout fit`: the farthest an observed run-out may lie from its path (m).
pub const FIT_MATCH_MAX_DIST_M: f64 = 100.0;
/// `runout fit`: bootstrap resamples.
pub const FIT_BOOTSTRAP: usize = 1000;
/// `runout fit`: the bootstrap's seed.
pub const FIT_SEED: u64 = 1;

/// A default's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Number(f64),
    Numbers(&'static [f64]),
    Whole(u64),
    Wholes(&'static [u32]),
    Text(&'static str),
}

impl Value {
    /// As the help and the job file write it: `10`, `0.5,0.8`, `gumbel`
    /// (numbers to 6 significant digits: 1/3333 as `0.00030003`).
    pub fn text(&self) -> String {
        let number = |v: f64| format!("{v:.5e}").parse::<f64>().map_or_else(|_| v.to_string(), |r| r.to_string());
        match self {
            Value::Number(v) => number(*v),
            Value::Numbers(v) => v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(","),
            Value::Whole(v) => v.to_string(),
            Value::Wholes(v) => v.iter().map(u32::to_string).collect::<Vec<_>>().join(","),
            Value::Text(t) => t.to_string(),
        }
    }

    fn json(&self) -> serde_json::Value {
        match self {
            Value::Number(v) => serde_json::json!(v),
            Value::Numbers(v) => serde_json::json!(v),
            Value::Whole(v) => serde_json::json!(v),
            Value::Wholes(v) => serde_json::json!(v),
            Value::Text(t) => serde_json::json!(t),
        }
    }
}

/// Which command a default belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// `runout run` and `runout fit` alike (the inputs and the beta point).
    Both,
    Run,
    Fit,
}

/// One default: the job-file key (the flag is `--` and the key with `-`
/// for `_`), the command, its value, its unit, and a rule that qualifies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Default {
    pub key: &'static str,
    pub command: Command,
    pub value: Value,
    pub unit: &'static str,
    pub rule: Option<&'static str>,
}

impl Default {
    pub fn flag(&self) -> String {
        format!("--{}", self.key.replace('_', "-"))
    }
}

const fn entry(key: &'static str, command: Command, value: Value, unit: &'static str) -> Default {
    Default { key, command, value, unit, rule: None }
}

/// Every default with a value, in the order of the help.
pub const TABLE: &[Default] = &[
    entry("id_field", Command::Both, Value::Text(ID_FIELD), ""),
    entry("split_max_dist", Command::Both, Value::Number(SPLIT_MAX_DIST_M), "m"),
    entry("out", Command::Both, Value::Text(OUT_DIR), ""),
    Default {
        key: "ds",
        command: Command::Both,
        value: Value::Number(PROFILE_STEP_M),
        unit: "m",
        rule: Some(PROFILE_STEP_RULE),
    },
    entry("beta_angle", Command::Both, Value::Number(beta::BETA_ANGLE_DEG), "deg"),
    entry("beta_min_run", Command::Both, Value::Number(beta::BETA_MIN_RUN_M), "m"),
    entry("model", Command::Run, Value::Text(MODEL), ""),
    entry("p", Command::Run, Value::Numbers(&runout::gumbel::DEFAULT_PROBABILITIES), ""),
    entry("range", Command::Run, Value::Text(ranges::DEFAULT_RANGE), ""),
    entry("extend_runout", Command::Run, Value::Number(EXTEND_RUNOUT_M), "m"),
    entry("rise_tolerance", Command::Run, Value::Number(runout::RISE_TOLERANCE_M), "m"),
    entry("line_width", Command::Run, Value::Number(LINE_WIDTH_M), "m"),
    entry("threads", Command::Both, Value::Whole(THREADS as u64), ""),
    entry("cache_mb", Command::Run, Value::Whole(CACHE_MB as u64), "MB"),
    entry("mu0", Command::Run, Value::Number(speed::TABLE_I_MU0), ""),
    Default {
        key: "d_air",
        command: Command::Run,
        value: Value::Number(speed::D_AIR_MAX),
        unit: "1/m",
        rule: Some("1/3333"),
    },
    entry("flow_length", Command::Run, Value::Number(FLOW_LENGTH_M), "m"),
    entry("rho", Command::Run, Value::Number(zones::SNOW_DENSITY_KG_M3), "kg/m3"),
    entry("speed_breaks", Command::Run, Value::Numbers(&zones::SPEED_BREAKS_MS), "m/s"),
    entry("pressure_breaks", Command::Run, Value::Numbers(&zones::PRESSURE_BREAKS_KPA), "kPa"),
    entry("zone_bound", Command::Run, Value::Text(ZONE_BOUND), ""),
    entry("map_scales", Command::Run, Value::Wholes(&crate::io::output::pages::STANDARD_SCALES), ""),
    entry("match_max_dist", Command::Fit, Value::Number(FIT_MATCH_MAX_DIST_M), "m"),
    entry("bootstrap", Command::Fit, Value::Whole(FIT_BOOTSTRAP as u64), ""),
    entry("seed", Command::Fit, Value::Whole(FIT_SEED), ""),
];

/// The default of `key`, from the table.
pub fn of(key: &str) -> Option<&'static Default> {
    TABLE.iter().find(|d| d.key == key)
}

/// `runout defaults --json`: the table as JSON, one object per default.
pub fn json() -> String {
    let list: Vec<serde_json::Value> = TABLE
        .iter()
        .map(|d| {
            serde_json::json!({
                "key": d.key,
                "flag": d.flag(),
                "command": match d.command {
                    Command::Both => "run,fit",
                    Command::Run => "run",
                    Command::Fit => "fit",
                },
                "value": d.value.json(),
                "text": d.value.text(),
                "unit": d.unit,
                "rule": d.rule,
            })
        })
        .collect();
    serde_json::to_string_pretty(&list).expect("plain JSON")
}

/// `runout defaults`: the table as text, one default a line.
pub fn text() -> String {
    let width = TABLE.iter().map(|d| d.flag().len()).max().unwrap_or(0);
    let mut out = String::new();
    for d in TABLE {
        let unit = if d.unit.is_empty() { String::new() } else { format!(" {}", d.unit) };
        let rule = d.rule.map(|r| format!(", {r}")).unwrap_or_default();
        let of = match d.command {
            Command::Both => "run, fit",
            Command::Run => "run",
            Command::Fit => "fit",
        };
        out.push_str(&format!("{:width$}  {:8}  {}{unit}{rule}\n", d.flag(), of, d.value.text()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::analysis::ZoneConfig;
    use crate::science::beta::BetaParams;

    /// The science's own `Default`s are the table's values.
    #[test]
    fn the_sciences_defaults_are_the_tables() {
        let beta = BetaParams::default();
        assert_eq!(of("beta_angle").unwrap().value, Value::Number(beta.angle_deg));
        assert_eq!(of("beta_min_run").unwrap().value, Value::Number(beta.min_run_m));
        let zones = ZoneConfig::default();
        assert_eq!(of("speed_breaks").unwrap().value, Value::Numbers(&[5.0, 10.0, 20.0, 30.0, 40.0]));
        assert_eq!(zones.speed.breaks, [5.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(zones.pressure.breaks, [3.0, 30.0]);
        assert_eq!(of("rho").unwrap().value, Value::Number(zones.rho));
        assert!(crate::science::ranges::RANGES.iter().any(|r| r.name == ranges::DEFAULT_RANGE));
    }

    /// The model and the zones' bound named in the table are the settings'
    /// own defaults (app/job.rs takes them as enums).
    #[test]
    fn the_named_defaults_are_the_settings_enums() {
        use clap::ValueEnum;
        let name = |v: clap::builder::PossibleValue| v.get_name().to_string();
        assert_eq!(name(crate::app::settings::ModelName::Gumbel.to_possible_value().unwrap()), MODEL);
        assert_eq!(name(crate::app::settings::ZoneBound::NoDrag.to_possible_value().unwrap()), ZONE_BOUND);
    }

    /// Whether `said` (the help's or the guide's words for a default) gives
    /// `d`'s value: numbers as numbers (the help may round, `0.0003` for
    /// 1/3333), lists and names as written, and the rule where there is one.
    fn says(d: &Default, said: &str) -> bool {
        let said = said.replace('`', "");
        let first = said.split([' ', ',', '(']).next().unwrap_or("");
        let value_ok = match d.value {
            Value::Number(v) => first.parse::<f64>().is_ok_and(|x| (x - v).abs() <= 1e-3 * v.abs().max(1e-12)),
            _ => {
                let text = d.value.text();
                said == text || said.starts_with(&format!("{text},")) || said.starts_with(&format!("{text} "))
            }
        };
        value_ok && d.rule.is_none_or(|r| said.contains(r))
    }

    /// `[default: X]` of each flag in a command's help: (flag, X).
    fn printed_defaults(help: &str) -> Vec<(String, String)> {
        let mut found = Vec::new();
        let mut flag = String::new();
        for line in help.lines() {
            let t = line.trim_start();
            if let Some(rest) = t.strip_prefix("--").or_else(|| t.split_once(", --").map(|(_, r)| r)) {
                flag = format!("--{}", rest.split([' ', '[', '<']).next().unwrap_or(""));
            }
            if let Some((_, after)) = line.split_once("[default: ") {
                found.push((flag.clone(), after.split(']').next().unwrap_or("").to_string()));
            }
        }
        found
    }

    fn help(command: clap::Command) -> String {
        command.term_width(0).render_help().to_string()
    }

    /// Every default the help of `runout run` and `runout fit` prints is
    /// the table's, and every number the help gives as a default is in the
    /// table: a default changed in one place and not the other fails here.
    #[test]
    fn the_help_prints_the_tables_defaults() {
        use clap::Args;
        let run = help(crate::app::commands::RunArgs::augment_args(clap::Command::new("run")));
        let fit = help(crate::app::commands::FitArgs::augment_args(clap::Command::new("fit")));
        for (text, command) in [(&run, Command::Run), (&fit, Command::Fit)] {
            let printed = printed_defaults(text);
            assert!(printed.len() > 5, "{printed:?}");
            for d in TABLE.iter().filter(|d| d.command == command || d.command == Command::Both) {
                let said = printed.iter().find(|(f, _)| *f == d.flag()).map(|(_, s)| s.as_str());
                let said = said.unwrap_or_else(|| panic!("{command:?} --help prints no default for {}", d.flag()));
                assert!(
                    says(d, said),
                    "{command:?} --help: {} [default: {said}], the table's {}",
                    d.flag(),
                    d.value.text()
                );
            }
            for (flag, said) in &printed {
                if said.starts_with(|c: char| c.is_ascii_digit()) {
                    let listed =
                        TABLE.iter().any(|d| d.flag() == *flag && (d.command == command || d.command == Command::Both));
                    assert!(listed, "{command:?} --help gives {flag} the default {said}, which the table lacks");
                }
            }
        }
    }

    /// docs/guide.md's table of flags gives each default of `runout run`
    /// as the table does.
    #[test]
    fn the_guide_gives_the_tables_defaults() {
        let guide = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/guide.md")).unwrap();
        let rows: Vec<Vec<&str>> = guide
            .lines()
            .filter(|l| l.starts_with("| `--"))
            .map(|l| l.split(" | ").map(|c| c.trim_matches(|c| c == '|' || c == ' ')).collect())
            .collect();
        for d in TABLE.iter().filter(|d| d.command != Command::Fit) {
            let flag = format!("`{} ", d.flag());
            let row = rows.iter().find(|r| r[0].starts_with(&flag) || r[0].contains(&format!("[{} ", d.flag())));
            let row = row.unwrap_or_else(|| panic!("docs/guide.md has no row for {}", d.flag()));
            assert!(says(d, row[1]), "docs/guide.md: {} | {} |, the table's {}", d.flag(), row[1], d.value.text());
        }
    }

    #[test]
    fn values_are_written_as_a_user_types_them() {
        assert_eq!(Value::Number(10.0).text(), "10");
        assert_eq!(Value::Number(0.2).text(), "0.2");
        assert_eq!(Value::Numbers(&[0.5, 0.8, 0.99]).text(), "0.5,0.8,0.99");
        assert_eq!(of("d_air").unwrap().value.text(), "0.00030003");
        assert_eq!(Value::Number(1234.5678).text(), "1234.57");
        let keys: Vec<&str> = TABLE.iter().map(|d| d.key).collect();
        let mut unique = keys.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), keys.len(), "one entry per key: {keys:?}");
    }
}
