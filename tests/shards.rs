//! `--shard K/N`: the shards of a run take every path exactly once, and
//! each path's rows are those of the single run.

mod common;

use common::*;
use std::collections::HashMap;

fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

#[test]
fn three_shards_hold_the_rows_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A parabolic slope, beta about 35 degrees, 1000 m to the 10 degree point.
    let z = |u: f64, v: f64| {
        let b = 2.0 * tan(35.0) - tan(10.0);
        let a = (b - tan(10.0)) / 2000.0;
        2500.0 - b * u + a * u * u + 3.0 * (v / 40.0).sin()
    };
    write_dem(&d.join("dem.tif"), &DemSpec { rows: 200, ..DemSpec::default() }, z);
    let feats: Vec<LineFeature> = (0..30)
        .map(|i| line(&format!("p{i}"), &[(10.0, 20.0 + 30.0 * i as f64), (2000.0, 25.0 + 30.0 * i as f64)]))
        .collect();
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &feats);
    let (dem, paths) = (d.join("dem.tif"), d.join("paths.gpkg"));
    let base = ["--dem", s(&dem), "--paths", s(&paths), "--plots", "false"];
    let whole = run(&d.join("whole"), &base);
    assert_eq!(whole.code, 0, "{}", whole.stderr);
    let key = |r: &HashMap<String, String>| r["path_id"].clone();
    let mut seen: Vec<String> = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let mut args = base.to_vec();
        args.extend(["--shard", &shard]);
        let part = run(&d.join(format!("shard{k}")), &args);
        assert_eq!(part.code, 0, "{}", part.stderr);
        for file in ["paths.csv", "runout.csv", "profiles.csv"] {
            let rows = part.csv(file);
            let ids: std::collections::HashSet<String> = rows.iter().map(key).collect();
            let theirs: Vec<_> = whole.csv(file).into_iter().filter(|r| ids.contains(&key(r))).collect();
            assert_eq!(rows, theirs, "shard {shard}: {file} rows differ from the single run's");
        }
        seen.extend(part.csv("paths.csv").iter().map(key));
        let manifest = std::fs::read_to_string(part.out.join("runout-run.json")).unwrap();
        assert!(manifest.contains(&format!("\"shard\": \"{shard}\"")), "the manifest records the shard");
    }
    seen.sort();
    let mut all: Vec<String> = whole.csv("paths.csv").iter().map(key).collect();
    all.sort();
    assert_eq!(seen, all, "every path in exactly one shard");
    let bad = run(&d.join("bad"), &[&base[..], &["--shard", "4/3"]].concat());
    assert_eq!(bad.code, 1);
    assert!(bad.stderr.contains("--shard 4/3: give K/N"), "{}", bad.stderr);
}
