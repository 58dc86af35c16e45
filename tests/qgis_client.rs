//! The maps as a QGIS user gets them, checked in QGIS itself (Debian's QGIS
//! 3.22, headless, as `.ci/setup` installs it): the bundled sample jobs are
//! run, then `tests/qgis/check_project.py` opens each run's `runout.qgs`,
//! exports its atlas to PDF, renders the map and reads report.html; GDAL's
//! own validator checks runout.gpkg.
//!
//! Without QGIS the test fails, naming the setup command (set
//! RUNOUT_SKIP_QGIS=1 to skip it on a machine without QGIS).

mod common;

use common::{qgis_present, read_csv, run, s, QGIS_PYTHON};
use serde_json::Value;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// What QGIS makes of the run in `run_dir` (check.json of the script).
fn check(run_dir: &Path, check_dir: &Path) -> Value {
    std::fs::create_dir_all(check_dir).unwrap();
    let o = Command::new(QGIS_PYTHON)
        .arg(root().join("tests/qgis/check_project.py"))
        .arg(run_dir)
        .arg(check_dir)
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", check_dir)
        .output()
        .unwrap();
    let json = std::fs::read_to_string(check_dir.join("check.json"))
        .unwrap_or_else(|_| panic!("QGIS check wrote nothing: {}", String::from_utf8_lossy(&o.stderr)));
    serde_json::from_str(&json).unwrap()
}

fn layer<'a>(c: &'a Value, name: &str) -> &'a Value {
    c["layers"].get(format!("runout_{name}")).unwrap_or_else(|| panic!("no layer {name} in {}", c["layers"]))
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|x| x.as_str().unwrap().to_string()).collect()
}

/// Checks one run of a sample job whose scenarios, in rank order, are
/// `scenarios` and whose zones show `shown` by default.
fn check_run(out: &Path, check_dir: &Path, scenarios: &[&str], shown: &str) {
    let paths = read_csv(&out.join("paths.csv"));
    let runouts = read_csv(&out.join("runout.csv"));
    let placed = runouts.iter().filter(|r| !r["x_runout_m"].is_empty()).count();
    let c = check(out, check_dir);
    assert_eq!(c["read"], true, "the project opens");

    // Every layer valid, in the DEM's CRS, styled.
    let crs: HashSet<&str> = c["layers"].as_object().unwrap().values().map(|l| l["crs"].as_str().unwrap()).collect();
    // Both samples' DEMs are in MGI / Austria Lambert.
    assert_eq!(crs, HashSet::from(["EPSG:31287"]), "every layer in the DEM's CRS");
    for (id, l) in c["layers"].as_object().unwrap() {
        assert_eq!(l["valid"], true, "{id} valid");
        assert!(!l["source"].as_str().unwrap().is_empty(), "{id}");
    }
    assert_eq!(layer(&c, "hillshade")["renderer"], "hillshade");
    assert_eq!(layer(&c, "paths")["features"], paths.len());
    assert_eq!(layer(&c, "beta_points")["features"], paths.iter().filter(|p| p["status"] == "ok").count());
    assert_eq!(layer(&c, "runout")["features"], runouts.len(), "every scenario in the atlas table's layer");
    for name in ["runout_lines", "runout_points"] {
        let l = layer(&c, name);
        assert_eq!(l["features"], placed, "{name}");
        assert_eq!(l["renderer"], "categorizedSymbol");
        assert_eq!(strings(&l["categories"]), scenarios, "{name}: one category per scenario, by rank");
    }
    for name in ["paths", "beta_points", "runout_lines"] {
        assert_eq!(layer(&c, name)["labels"], true, "{name} labelled");
        assert!(
            c["labels_placed"][format!("runout_{name}")].as_u64().unwrap_or(0) > 0,
            "{name}: labels drawn {}",
            c["labels_placed"]
        );
    }
    for name in ["pressure_envelope", "pressure_envelope_polygons"] {
        let l = layer(&c, name);
        assert_eq!(l["renderer"], "categorizedSymbol");
        assert_eq!(strings(&l["categories"]), ["yellow (0-3 kPa)", "blue (3-30 kPa)", "red (30+ kPa)"]);
    }
    for name in ["speed_zones", "pressure_zone_polygons"] {
        let l = layer(&c, name);
        assert_eq!(l["renderer"], "RuleRenderer", "{name}");
        let rules = l["rules"].as_array().unwrap();
        let names: Vec<&str> = rules.iter().map(|r| r[0].as_str().unwrap()).collect();
        assert_eq!(names, scenarios, "{name}: a rule per scenario");
        let active: Vec<&str> = rules.iter().filter(|r| r[1] == true).map(|r| r[0].as_str().unwrap()).collect();
        assert_eq!(active, [shown], "{name}: one scenario shown");
    }

    // The atlas: one page per path.
    assert_eq!(c["atlas"]["enabled"], true);
    assert_eq!(c["atlas"]["features"], paths.len());
    assert_eq!(c["atlas"]["export"], 0, "{}", c["atlas"]["error"]);
    assert_eq!(c["atlas"]["pdf_pages"], paths.len(), "one PDF page per path");

    // Adjacent polygons share their boundaries: one part per path (and
    // per scenario).
    for (layer, parts) in c["dissolved_parts"].as_object().unwrap() {
        for (key, n) in parts.as_object().unwrap() {
            assert_eq!(n, 1, "{layer} of {key} dissolves into {n} parts");
        }
    }
    assert!(!c["dissolved_parts"]["pressure_envelope_polygons"].as_object().unwrap().is_empty());

    // report.html: well-formed, every path with its plot.
    let r = &c["report_html"];
    assert_eq!(r["well_formed"], true, "{r}");
    let figures = strings(&r["figures"]);
    let expected: Vec<String> = paths.iter().map(|p| format!("path {}", p["path_id"])).collect();
    assert_eq!(figures, expected);
    assert_eq!(r["plots"], paths.len());

    // GDAL's own GeoPackage validator, with its extra checks.
    let v = Command::new(QGIS_PYTHON)
        .args(["-m", "osgeo_utils.samples.validate_gpkg", "--extra"])
        .arg(out.join("runout.gpkg"))
        .output()
        .unwrap();
    assert!(
        v.status.success() && v.stdout.is_empty() && v.stderr.is_empty(),
        "validate_gpkg: {}{}",
        String::from_utf8_lossy(&v.stdout),
        String::from_utf8_lossy(&v.stderr)
    );
    // QGIS 3.22's GDAL (3.6) reads every layer without a word: the version
    // written is one it knows (a GDAL 3.12 build writes 1.2, not its 1.4).
    let said = Command::new(QGIS_PYTHON)
        .args([
            "-c",
            "import sys\nfrom osgeo import gdal\nsaid = []\ngdal.PushErrorHandler(lambda c, n, m: said.append(m))\n\
             ds = gdal.OpenEx(sys.argv[1], gdal.OF_VECTOR)\n\
             n = sum(ds.GetLayer(i).GetFeatureCount() for i in range(ds.GetLayerCount()))\n\
             print(gdal.VersionInfo('RELEASE_NAME'), n, '|'.join(said), sep=';')",
        ])
        .arg(out.join("runout.gpkg"))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&said.stdout).into_owned();
    let words: Vec<&str> = said.trim_end_matches('\n').splitn(3, ';').collect();
    assert!(words.len() == 3 && words[0].starts_with("3.") && words[1].parse::<u64>().unwrap() > 0, "{said}");
    assert_eq!(words[2], "", "GDAL {} warns opening runout.gpkg", words[0]);
}

#[test]
fn sample_maps_open_in_qgis_with_one_atlas_page_per_path() {
    if !qgis_present() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let kot = tmp.path().join("kot");
    let r = run(&kot, &[s(&root().join("samples/avakot/runout.toml"))]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The folder moved as a whole: the project's sources are relative.
    let moved = tmp.path().join("kot-moved");
    std::fs::rename(&kot, &moved).unwrap();
    check_run(&moved, &tmp.path().join("check-kot"), &["+1 SD", "0 SD", "-1 SD", "-2 SD"], "-2 SD");

    // Three paths with failed scenarios, Gumbel; the zones show p = 0.9.
    let gar = tmp.path().join("gar");
    let r = run(&gar, &[s(&root().join("samples/avagar/runout-gumbel.toml")), "--map-scenario", "0.9"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    check_run(&gar, &tmp.path().join("check-gar"), &["p=0.5", "p=0.8", "p=0.9", "p=0.95"], "p=0.9");
}

/// `--project false` writes no project; an unknown --map-scenario is refused
/// with the run's scenarios named.
#[test]
fn project_and_map_scenario_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let job = root().join("samples/avakot/runout.toml");
    let r = run(&tmp.path().join("a"), &[s(&job), "--project", "false"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!tmp.path().join("a/runout.qgs").exists());
    assert!(tmp.path().join("a/report.html").exists());
    let r = run(&tmp.path().join("b"), &[s(&job), "--map-scenario", "p=0.9"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("--map-scenario p=0.9 is not one of this run's scenarios: 0 SD, -1 SD, -2 SD, +1 SD"),
        "{}",
        r.stderr
    );
}
