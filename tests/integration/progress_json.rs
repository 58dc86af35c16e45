//! `--progress json`: every line on stderr is one JSON object, the events
//! count every path, and each failed path or scenario is an event of its
//! own, as a program reading them (the QGIS plugin) needs.

use crate::common::*;
use serde_json::Value;

fn events(stderr: &str) -> Vec<Value> {
    stderr
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap_or_else(|e| panic!("not a JSON line ({e}): {l}")))
        .collect()
}

fn of<'a>(events: &'a [Value], kind: &str) -> Vec<&'a Value> {
    events.iter().filter(|e| e["event"] == kind).collect()
}

/// The avaGar Gumbel sample: 3 paths, 4 scenarios each, 6 of them past
/// the paths' ends and the DEM's edge, 5 up the far side of the valley,
/// outside the model (their status in runout.csv).
#[test]
fn json_lines_count_every_path_and_each_failure() {
    let dir = tempfile::tempdir().unwrap();
    let job = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout-gumbel.toml");
    let r = run(&dir.path().join("out"), &[s(&job), "--progress", "json"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let ev = events(&r.stderr);
    assert_eq!(ev.first().unwrap()["event"], "start");
    assert_eq!(ev.last().unwrap()["event"], "end");
    let start = &ev[0];
    assert_eq!(start["command"], "run");
    assert_eq!(start["paths"], 3);
    assert_eq!(start["scenarios"], serde_json::json!(["p=0.5", "p=0.8", "p=0.9", "p=0.95"]));
    let progress = of(&ev, "progress");
    let last = progress.last().unwrap();
    assert_eq!((last["done"].as_u64(), last["total"].as_u64()), (Some(3), Some(3)));
    let done: Vec<u64> = progress.iter().map(|p| p["done"].as_u64().unwrap()).collect();
    assert!(done.windows(2).all(|w| w[0] < w[1]), "done only grows: {done:?}");
    assert!(last["paths_per_second"].as_f64().unwrap() > 0.0);
    // One path_error per scenario without a result, naming path and scenario.
    let runout = r.csv("runout.csv");
    let failed: Vec<(String, String)> = runout
        .iter()
        .filter(|row| row["status"] != "ok")
        .map(|row| (row["path_id"].clone(), row["scenario"].clone()))
        .collect();
    assert_eq!(failed.len(), 11);
    let errors: Vec<(String, String)> = of(&ev, "path_error")
        .iter()
        .map(|e| (e["path_id"].as_str().unwrap().to_string(), e["scenario"].as_str().unwrap().to_string()))
        .collect();
    assert_eq!(errors, failed);
    let said =
        |words: &str| of(&ev, "path_error").iter().filter(|e| e["message"].as_str().unwrap().contains(words)).count();
    assert_eq!((said("past the end of the path"), said(": outside the model: ")), (6, 5));
    let end = ev.last().unwrap();
    assert_eq!(end["exit_code"], 2);
    assert_eq!((end["paths"].as_u64(), end["paths_ok"].as_u64()), (Some(3), Some(3)));
    assert_eq!((end["scenarios"].as_u64(), end["scenarios_complete"].as_u64()), (Some(12), Some(1)));
    let files: Vec<&str> = end["files"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
    for want in ["runout.gpkg", "runout.qgs", "paths.csv", "runout-run.json", "profiles/Gar.svg"] {
        assert!(files.contains(&want), "{want} not in {files:?}");
    }
    assert!(files.iter().all(|f| r.out.join(f).is_file()), "every file named is there");
    // stdout keeps its summary line.
    assert!(r.stdout.starts_with("3 paths (3 ok, 0 failed)"), "{}", r.stdout);
}

/// A fatal error is an error event and an end with exit code 1.
#[test]
fn a_fatal_error_is_an_error_event_then_the_end() {
    let dir = tempfile::tempdir().unwrap();
    let job = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout-gumbel.toml");
    let missing = dir.path().join("nothing.tif");
    let r = run(&dir.path().join("out"), &[s(&job), "--dem", s(&missing), "--progress", "json"]);
    assert_eq!(r.code, 1);
    let ev = events(&r.stderr);
    assert_eq!(ev.len(), 2, "{}", r.stderr);
    assert_eq!(ev[0]["event"], "error");
    assert!(ev[0]["message"].as_str().unwrap().contains("nothing.tif"), "{}", ev[0]);
    assert_eq!(ev[1], serde_json::json!({"event": "end", "exit_code": 1}));
}

/// Usage errors and GDAL's own messages reach a program as JSON lines too:
/// every stderr line parses, a bad flag is an `error` and an `end`.
#[test]
fn usage_errors_and_gdals_words_are_json_lines() {
    for args in [vec!["run", "--progress", "json", "--bogus"], vec!["run", "--progress=json", "--ds"]] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout")).args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(1));
        let ev = events(&String::from_utf8_lossy(&o.stderr));
        assert_eq!(ev.len(), 2, "{args:?}: {ev:?}");
        assert_eq!(ev[0]["event"], "error");
        assert!(!ev[0]["message"].as_str().unwrap().starts_with("error:"), "{}", ev[0]);
        assert_eq!(ev[1], serde_json::json!({"event": "end", "exit_code": 1}));
    }
    // A CRS PROJ does not know makes GDAL speak: its words come as a
    // warning event, never raw.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec::default(), |u, _| 2000.0 - 0.5 * u.min(1200.0));
    let (x0, y0) = map(20.0, 50.0);
    let (x1, y1) = map(2300.0, 50.0);
    std::fs::write(
        d.join("paths.geojson"),
        format!(
            r#"{{"type":"FeatureCollection","crs":{{"type":"name","properties":{{"name":"urn:ogc:def:crs:EPSG::999999"}}}},"features":[
            {{"type":"Feature","properties":{{"id":"a"}},"geometry":{{"type":"LineString","coordinates":[[{x0},{y0}],[{x1},{y1}]]}}}}]}}"#
        ),
    )
    .unwrap();
    let r = run(
        &d.join("out"),
        &[
            "--dem",
            s(&d.join("dem.tif")),
            "--paths",
            s(&d.join("paths.geojson")),
            "--progress",
            "json",
            "--plots",
            "false",
        ],
    );
    let ev = events(&r.stderr);
    assert!(
        ev.iter().any(|e| e["event"] == "warning" && e["message"].as_str().unwrap().contains("GDAL error: PROJ")),
        "{}",
        r.stderr
    );
}
