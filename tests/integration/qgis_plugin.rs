//! The QGIS plugin as a QGIS user gets it: `runout qgis-plugin` writes the
//! zip, `tests/qgis/check_plugin.py` installs it into Debian's QGIS 3.22
//! (headless), runs both Processing algorithms through `processing.run`,
//! and reports; here the report is checked, and the plugin's runs against
//! the command line with the job file each run leaves.
//!
//! Without QGIS the test fails, naming the setup command (set
//! RUNOUT_SKIP_QGIS=1 to skip it on a machine without QGIS).
//!
//! Unix only: it drives Debian's QGIS through Debian's /usr/bin/python3;
//! the Windows build's tests (under Wine, `.ci/windows --test`) have no
//! QGIS for Windows to drive.
#![cfg(unix)]

use crate::common;
use crate::common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The command line run with the job file the plugin left in `plugin_out`,
/// into `cli_out`: the same files, byte for byte, but the manifest, the
/// job itself and those in `differ` (checked by the caller).
fn same_as_command_line(plugin_out: &Path, cli_out: &Path, differ: &[&str]) {
    let job = plugin_out.join("job/runout.toml");
    let r = run(cli_out, &[s(&job)]);
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    let mut skip = vec!["runout-run.json", "job"];
    skip.extend(differ);
    let (a, b) = (files_in(plugin_out, &skip), files_in(cli_out, &skip));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name}: the plugin's run differs from the command line's with its job");
    }
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|x| x.as_str().unwrap_or_default().to_string()).collect()
}

#[test]
fn the_plugin_runs_both_algorithms_in_qgis() {
    if !qgis_present() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let zip = Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["qgis-plugin", "--local", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(zip.status.success(), "{}", String::from_utf8_lossy(&zip.stderr));
    let fit_case = dir.path().join("fit-case");
    std::fs::create_dir_all(&fit_case).unwrap();
    common::fit_case::setup(&fit_case, true);
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let o = Command::new(QGIS_PYTHON)
        .arg(repo.join("tests/qgis/check_plugin.py"))
        .arg(dir.path().join("runout_processing.zip"))
        .arg(env!("CARGO_BIN_EXE_runout"))
        .arg(&repo)
        .arg(&fit_case)
        .arg(&work)
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", &work)
        // A user folder of QGIS's Python of the test's own: no runout
        // package the machine's user installed is found there.
        .env("PYTHONUSERBASE", work.join("user"))
        .output()
        .unwrap();
    let c = qgis_report(&work, &o);
    assert_eq!(c["plugin_started"], true, "QGIS starts the plugin from the zip");
    assert_eq!(c["metadata"]["hasprocessingprovider"], "yes");
    assert_eq!(c["metadata"]["qgisminimumversion"], "3.22");
    assert_eq!(c["provider"], true);
    assert_eq!(strings(&c["algorithms"]), ["runout:runout_fit", "runout:runout_run"]);
    // The model choices come from `runout ranges --json`.
    let models = strings(&c["models"]);
    assert!(
        models[0].contains("western-norway") && models.iter().any(|m| m.contains("ab-austria-small")),
        "{models:?}"
    );

    // A: the sample's layers from their files.
    let a = &c["a"];
    assert!(a["error"].is_null(), "{}", a["error"]);
    let out_a = work.join("a");
    let paths = read_csv(&out_a.join("paths.csv"));
    let runouts = read_csv(&out_a.join("runout.csv"));
    assert_eq!(paths.len(), 3);
    assert_eq!(a["result"]["EXIT_CODE"], 2, "some Gumbel run-outs lie past the sample's ends");
    assert_eq!(a["result"]["PATHS"], 3);
    let failed = runouts.iter().filter(|r| r["status"] != "ok").count();
    assert!(failed > 0);
    assert_eq!(a["result"]["SCENARIOS_INCOMPLETE"], failed);
    let progress: Vec<f64> = a["log"]["progress"].as_array().unwrap().iter().map(|p| p.as_f64().unwrap()).collect();
    assert_eq!(progress.last().copied(), Some(100.0), "progress reaches 100 %: {progress:?}");
    let errors = strings(&a["log"]["errors"]);
    assert_eq!(errors.len(), failed, "each scenario without a result in the log: {errors:?}");
    assert!(
        errors.iter().all(|e| e.starts_with("path Gar")
            && (e.contains("past the end of the path") || e.contains(": outside the model: "))),
        "{errors:?}"
    );
    // The layers in the project, in the job's group, valid and styled.
    let group = &a["group"];
    let layers = group["layers"].as_array().unwrap();
    let by_name = |n: &str| layers.iter().find(|l| l["name"] == n).unwrap_or_else(|| panic!("no layer {n}: {group}"));
    for l in layers {
        assert_eq!(l["valid"], true, "{l}");
    }
    // The plugin's layer tree is runout's own (`runout layers --json`): the
    // GeoPackage's map layers of this run that runout draws, in that order
    // and with those titles.
    let listed = std::process::Command::new(env!("CARGO_BIN_EXE_runout")).args(["layers", "--json"]).output().unwrap();
    let listed: Value = serde_json::from_slice(&listed.stdout).unwrap();
    let in_gpkg = gdal::Dataset::open(out_a.join("runout.gpkg")).unwrap();
    let expected: Vec<String> = listed
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| {
            l["source"] == "gpkg"
                && l["geometry"] != "none"
                && l["style"] != "none"
                && in_gpkg.layer_by_name(l["name"].as_str().unwrap()).is_ok()
        })
        .map(|l| l["title"].as_str().unwrap().to_string())
        .collect();
    let titles: Vec<String> = layers.iter().map(|l| l["name"].as_str().unwrap().to_string()).collect();
    assert_eq!(titles, expected);
    // Styled as the run styled them (the GeoPackage's default styles).
    for (name, renderer) in [
        ("paths", "RuleRenderer"),
        ("run-out lines", "categorizedSymbol"),
        ("run-out points", "categorizedSymbol"),
        ("speed classes along the path (envelope)", "categorizedSymbol"),
        ("pressure classes along the path (envelope)", "categorizedSymbol"),
        ("speed classes per scenario along the path", "RuleRenderer"),
    ] {
        assert_eq!(by_name(name)["renderer"], renderer, "{name}");
    }
    for name in ["paths", "run-out lines", "beta points"] {
        assert_eq!(by_name(name)["labels"], true, "{name} labelled");
    }
    assert_eq!(by_name("paths")["features"], 3);
    // A point for each placed run-out, inside the model or not.
    let placed = runouts.iter().filter(|r| !r["x_runout_m"].is_empty()).count();
    assert_eq!(by_name("run-out points")["features"], placed);
    // Shown as runout.qgs shows them: the pressure envelope (its lines, the
    // sample having no widths), the rest one click away.
    for (name, shown) in [
        ("run-out lines", true),
        ("paths", true),
        ("pressure classes along the path (envelope)", true),
        ("speed classes along the path (envelope)", false),
        ("run-out points", false),
        ("speed classes per scenario along the path", false),
    ] {
        assert_eq!(by_name(name)["visible"], shown, "{name}");
    }
    let tip = by_name("paths")["map_tip"].as_str().unwrap().to_string();
    assert!(tip.contains(&format!("src=\"file://{}/[% \"plot\" %]\"", out_a.display())), "{tip}");
    assert_eq!(strings(&by_name("paths")["actions"]), ["Open long-profile plot"]);
    assert_eq!(
        strings(&group["subgroups"]),
        ["Run-out", "Paths", "Inputs given", "Envelope of the scenarios", "Zones per scenario", "Terrain"]
    );
    // The job it leaves makes the same run from the command line.
    same_as_command_line(&out_a, &work.join("a-cli"), &[]);

    // B: a memory layer with 2 of its 3 paths selected, exported for the run.
    let b = &c["b"];
    assert!(b["error"].is_null(), "{}", b["error"]);
    let out_b = work.join("b");
    let ids: Vec<String> = read_csv(&out_b.join("paths.csv")).iter().map(|r| r["path_id"].clone()).collect();
    assert_eq!(ids, strings(&b["selected"]), "the selection, and only it");
    assert!(out_b.join("job/paths.gpkg").exists(), "the exported paths stay with the job");
    // The report names the paths file the run read (the export's first
    // place); everything else is the same.
    same_as_command_line(&out_b, &work.join("b-cli"), &["report.html"]);
    let settings_row = |p: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(p.join("report.html")).unwrap();
        // The run's time masked as in the other comparisons.
        let text = String::from_utf8(comparable("report.html", text.into_bytes())).unwrap();
        text.lines().filter(|l| !l.starts_with("<tr><th class=\"t\">paths</th>")).map(String::from).collect()
    };
    assert_eq!(settings_row(&out_b), settings_row(&work.join("b-cli")), "report.html differs but in its paths row");
    let paths_b = b["group"]["layers"].as_array().unwrap().iter().find(|l| l["name"] == "paths").unwrap();
    assert_eq!(paths_b["features"], 2);

    // C: cancelled part-way, the folder keeps the run it held.
    let cancelled = &c["c"];
    assert!(cancelled["result"].is_null());
    let message = cancelled["error"].as_str().unwrap();
    assert!(message.contains("cancelled") && message.contains("keeps the previous run"), "{message}");
    let progress: Vec<f64> = cancelled["progress"].as_array().unwrap().iter().map(|p| p.as_f64().unwrap()).collect();
    assert!(progress.iter().any(|p| *p > 0.0 && *p < 100.0), "stopped part-way: {progress:?}");
    assert_eq!(cancelled["unchanged"], true, "the previous run is intact");
    assert!(cancelled["files"].as_u64().unwrap() > 10);
    assert_eq!(cancelled["leftovers"], serde_json::json!([]));

    // D: the fit, and its fit.json feeding the run.
    let fit = &c["fit"];
    assert!(fit["error"].is_null(), "{}", fit["error"]);
    let u = fit["result"]["U"].as_f64().unwrap();
    let b_ = fit["result"]["B"].as_f64().unwrap();
    let file: Value = serde_json::from_str(&std::fs::read_to_string(work.join("fit/fit.json")).unwrap()).unwrap();
    assert_eq!((u, b_), (file["gumbel"]["u"].as_f64().unwrap(), file["gumbel"]["b"].as_f64().unwrap()));
    assert!((u - common::fit_case::U).abs() < 0.03 && (b_ - common::fit_case::B).abs() < 0.03, "u {u}, b {b_}");
    assert_eq!(fit["result"]["PATHS_FITTED"], common::fit_case::N);
    // The bootstrap's intervals, as fit.json has them (1000 resamples, seed 1).
    let end = |k: &str| fit["result"][k].as_f64().unwrap_or(f64::NAN);
    assert_eq!(end("U_LOW"), file["gumbel_bootstrap"]["u"]["low"].as_f64().unwrap());
    assert!(end("U_LOW") < u && u < end("U_HIGH") && end("B_LOW") < b_ && b_ < end("B_HIGH"), "{}", fit["result"]);
    assert_eq!(file["gumbel_bootstrap"]["resamples"], 1000);
    assert!(work.join("fit/fit_gumbel.svg").exists());
    let fitted = &c["fitted"];
    assert!(fitted["error"].is_null(), "{}", fitted["error"]);
    let job = std::fs::read_to_string(work.join("fitted/job/runout.toml")).unwrap();
    assert!(job.contains("fit = ") && job.contains("model = \"gumbel\""), "{job}");

    // E: the binary missing, or too old, said with the fix.
    // F: the DEM's file has no CRS; the run takes QGIS's, and the terrain
    // and the print atlas go into the project, their pages in true scale.
    let f = &c["f"];
    assert!(f["error"].is_null(), "{}", f["error"]);
    assert!(f["job"].as_str().unwrap().contains("dem_crs = \"EPSG:31287\""), "{}", f["job"]);
    assert!(f["job"].as_str().unwrap().contains("map_project = \"Gartal hazard study\""), "{}", f["job"]);
    assert!(strings(&f["layouts"]).iter().any(|l| l.starts_with("Atlas of paths")), "{}", f["layouts"]);
    assert_eq!(f["atlas"]["coverage"], "atlas pages");
    assert_eq!(f["atlas"]["count"], 4, "an overview and three paths");
    // One Terrain group: the run's contours over the hillshade over the DEM.
    let terrain = f["terrain"].as_array().unwrap();
    let names: Vec<&str> = terrain.iter().map(|t| t[0].as_str().unwrap()).collect();
    assert_eq!(names, ["contours", "hillshade", "DEM"], "{terrain:?}");
    // Multiplied, and in the CRS QGIS gave the DEM.
    assert_eq!(terrain[1], serde_json::json!(["hillshade", true, "hillshade", true, "EPSG:31287"]), "multiplied");
    assert_eq!((terrain[2][2].as_str(), terrain[2][4].as_str()), (Some("singlebandpseudocolor"), Some("EPSG:31287")));
    for p in f["pages"].as_array().unwrap() {
        let (scale, true_scale) = (p["scale"].as_f64().unwrap(), p["scale_from_extent"].as_f64().unwrap());
        assert!((scale / true_scale - 1.0).abs() < 0.01 && scale > 2000.0, "{scale} against {true_scale}");
        assert!(p["outside"].as_array().unwrap().is_empty(), "{}", p["outside"]);
        // The signing block given in QGIS, and the run's date and version.
        let subtitle = p["items"]["runout-subtitle"]["text"].as_str().unwrap();
        assert!(subtitle.contains("Project: Gartal hazard study  ·  Author: A. Muster  ·  Date: 20"), "{subtitle}");
        let about = p["items"]["runout-about"]["text"].as_str().unwrap();
        let by = format!(" by runout {}", env!("CARGO_PKG_VERSION"));
        assert!(about.contains(&by) && !about.contains("Run  by"), "{about}");
        if p["kind"] == "path" {
            let rows = p["scenarios"]["rows"].as_array().unwrap();
            assert_eq!(rows.len(), 4, "the page's table finds the run's scenarios: {rows:?}");
            assert_eq!(p["items"]["runout-plot"]["exported"], true);
        }
    }

    // Numbers shown as a user types them, and parameters named in words.
    let decimals = &c["decimals"];
    assert_eq!(
        (decimals["BETA_ANGLE"].as_u64(), decimals["MU0"].as_u64(), decimals["RHO"].as_u64()),
        (Some(1), Some(3), Some(0)),
        "{decimals}"
    );
    assert!(decimals.as_object().unwrap().values().all(|d| d.is_u64()), "every number: {decimals}");
    let labels = &c["labels"];
    assert!(labels["BETA_ANGLE"].as_str().unwrap().starts_with("Slope angle that marks the beta point"), "{labels}");
    assert_eq!(labels["ZONE_BOUND"], "Speed bound the classes map");
    // The parameters' defaults and their labels' words are the binary's
    // (`runout defaults --json`), the plugin holding none of its own.
    let listed = Command::new(env!("CARGO_BIN_EXE_runout")).args(["defaults", "--json"]).output().unwrap();
    let listed: Value = serde_json::from_slice(&listed.stdout).unwrap();
    let default = |key: &str| listed.as_array().unwrap().iter().find(|d| d["key"] == key).unwrap().clone();
    let (run_defaults, fit_defaults) = (&c["defaults"], &c["fit_defaults"]);
    for (param, key) in [("BETA_ANGLE", "beta_angle"), ("BETA_MIN_RUN", "beta_min_run"), ("THREADS", "threads")] {
        assert_eq!(run_defaults[param].as_f64(), default(key)["value"].as_f64(), "{param}: {run_defaults}");
    }
    assert_eq!(run_defaults["PROBABILITIES"], default("p")["text"]);
    assert_eq!((fit_defaults["BOOTSTRAP"].as_u64(), fit_defaults["SEED"].as_u64()), (Some(1000), Some(1)));
    let model = run_defaults["MODEL"].as_u64().unwrap() as usize;
    assert!(models[model].starts_with("Gumbel run-out ratio, range western-norway"), "{}", models[model]);
    assert_eq!(run_defaults["ZONE_BOUND"], 0, "no-drag");
    for (param, key) in [("DS", "ds"), ("RHO", "rho"), ("SPEED_BREAKS", "speed_breaks"), ("BETA_ANGLE", "beta_angle")] {
        let d = default(key);
        let rule = d["rule"].as_str().map(|r| format!(", {r}")).unwrap_or_default();
        let words = format!("default {}{rule}", d["text"].as_str().unwrap());
        assert!(labels[param].as_str().unwrap().contains(&words), "{param}: {} lacks {words}", labels[param]);
    }
    assert!(c["fit_labels"]["MATCH_MAX_DIST"].as_str().unwrap().contains("default 100"), "{}", c["fit_labels"]);

    let missing = c["missing"]["error"].as_str().unwrap();
    assert!(
        missing.contains("runout was not found (not set in the Processing options, not in QGIS's Python, not on PATH)")
            && missing.contains("Plugins > runout > Install runout...")
            && missing.contains("Processing > Options > Providers > runout"),
        "{missing}"
    );
    // G: the beta line given in QGIS moves ABKot's beta point as on the
    // command line (samples/avakot/runout-beta-line.toml).
    assert!(c["g"]["error"].is_null(), "{}", c["g"]["error"]);
    let g = read_csv(&work.join("g/paths.csv"));
    assert_eq!((g[0]["beta_source"].as_str(), g[0]["x_beta_m"].as_str()), ("given", "1580.00"));
    assert_eq!(g[0]["x_beta_rule_m"], "1520.00");
    // H: a region drawn in QGIS gives ABKot its range.
    assert!(c["h"]["error"].is_null(), "{}", c["h"]["error"]);
    let h = read_csv(&work.join("h/paths.csv"));
    assert_eq!((h[0]["status"].as_str(), h[0]["range"].as_str()), ("ok", "western-norway"));
    let job = std::fs::read_to_string(c["h"]["result"]["JOB"].as_str().unwrap()).unwrap();
    assert!(job.contains("ranges = ") && job.contains("ranges_layer = \"ranges\""), "{job}");
    let old = c["old"]["error"].as_str().unwrap();
    assert!(
        old.contains("is runout 0.0.9; this plugin needs 0.1.0 or later") && old.contains("pip install runout"),
        "{old}"
    );
    // The message names which binary it ran, and where it came from.
    assert!(old.starts_with("the runout set in the Processing options ("), "{old}");
    assert!(missing.contains("runout_processing-PLATFORM.zip"), "{missing}");
    assert!(!work.join("e").exists(), "nothing was run");
}

/// Whether `tool` (a Debian package's command: bandit, flake8) is here; a
/// skip naming the setup command where it is not (a failure under CI).
fn tool_present(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
        || skip(&format!("{tool} is not installed (bash .ci/setup --tests installs it)"))
}

/// The zip as the official QGIS plugin repository checks an upload: at
/// most 25 MB, no compiled Python, VCS or macOS folders, no executable
/// file; a LICENSE; metadata.txt with every required key (the version
/// Cargo.toml's, an icon that is in the zip, `experimental` for 0.x);
/// Bandit and flake8 clean at their default settings; runout started
/// through QProcess, never a shell or Python's subprocess.
#[test]
fn the_plugin_zip_passes_the_repositorys_checks() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["qgis-plugin", "--local", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("not the repository's form"));
    let zip_path = dir.path().join("runout_processing.zip");
    assert!(std::fs::metadata(&zip_path).unwrap().len() < 25 << 20, "at most 25 MB");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&zip_path).unwrap()).unwrap();
    let unpacked = dir.path().join("unpacked");
    let mut names = Vec::new();
    for i in 0..archive.len() {
        let entry = archive.by_index(i).unwrap();
        let name = entry.name().unwrap().to_string();
        for banned in [".pyc", "__pycache__", ".git", "__MACOSX"] {
            assert!(!name.contains(banned), "{name} in the zip");
        }
        if entry.is_file() {
            let mode = entry.unix_mode().unwrap_or(0o644);
            assert_eq!(mode & 0o111, 0, "{name} is executable ({mode:o})");
        }
        names.push(name);
    }
    archive.extract(&unpacked).unwrap();
    let plugin = unpacked.join("runout_processing");
    let license = std::fs::read_to_string(plugin.join("LICENSE")).unwrap();
    assert!(license.starts_with("MIT License") && plugin.join("LICENSE-APACHE").is_file());
    // metadata.txt: every key the repository requires, and the ones it
    // takes from Cargo.toml where Cargo.toml has them.
    let metadata = std::fs::read_to_string(plugin.join("metadata.txt")).unwrap();
    let value = |key: &str| {
        metadata.lines().find_map(|l| l.strip_prefix(&format!("{key}="))).map(str::trim).unwrap_or("").to_string()
    };
    for key in ["name", "description", "about", "qgisMinimumVersion", "author", "changelog", "category"] {
        assert!(!value(key).is_empty(), "metadata.txt lacks {key}: {metadata}");
    }
    assert_eq!(value("version"), env!("CARGO_PKG_VERSION"));
    assert!(value("changelog").starts_with(&format!("{}:", env!("CARGO_PKG_VERSION"))), "{}", value("changelog"));
    assert_eq!(value("experimental"), if env!("CARGO_PKG_VERSION").starts_with("0.") { "True" } else { "False" });
    assert!(plugin.join(value("icon")).is_file(), "icon={}", value("icon"));
    let package = runout::app::plugin_metadata::Package::of_this_build();
    if package.placeholders().is_empty() {
        for key in ["email", "homepage", "repository", "tracker"] {
            assert!(!value(key).is_empty(), "metadata.txt lacks {key}");
        }
    } else {
        // The repository's form is refused while they are not the project's.
        let o = Command::new(env!("CARGO_BIN_EXE_runout"))
            .args(["qgis-plugin", "--out"])
            .arg(dir.path().join("repo"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        let said = String::from_utf8_lossy(&o.stderr);
        for p in package.placeholders() {
            assert!(said.contains(&p), "{p}: {said}");
        }
        assert!(!dir.path().join("repo/runout_processing.zip").exists());
    }
    // No shell and no subprocess: QProcess with an argument list.
    for name in names.iter().filter(|n| n.ends_with(".py")) {
        let text = std::fs::read_to_string(unpacked.join(name)).unwrap();
        assert!(
            !text.contains("import subprocess") && !text.contains("shell=True") && !text.contains("os.system"),
            "{name}"
        );
    }
    for tool in ["bandit", "flake8"] {
        if !tool_present(tool) {
            continue;
        }
        let args: &[&str] = if tool == "bandit" { &["-q", "-r", "runout_processing"] } else { &["runout_processing"] };
        let o = Command::new(tool).args(args).current_dir(&unpacked).output().unwrap();
        assert!(
            o.status.success(),
            "{tool}: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
