//! `--shard K/N`: the shards of a run take every path exactly once, and
//! each path's rows are those of the single run.

use crate::common::*;
use std::collections::HashMap;

fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

/// A parabolic slope, beta about 35 degrees, 1000 m to the 10 degree point.
fn slope(u: f64, v: f64) -> f64 {
    let b = 2.0 * tan(35.0) - tan(10.0);
    let a = (b - tan(10.0)) / 2000.0;
    2500.0 - b * u + a * u * u + 3.0 * (v / 40.0).sin()
}

#[test]
fn three_shards_hold_the_rows_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec { rows: 200, ..DemSpec::default() }, slope);
    let feats: Vec<LineFeature> = (0..30)
        .map(|i| line(&format!("p{i}"), &[(10.0, 20.0 + 30.0 * i as f64), (2000.0, 25.0 + 30.0 * i as f64)]))
        .collect();
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &feats);
    let (dem, paths) = (d.join("dem.tif"), d.join("paths.gpkg"));
    let base = ["--dem", s(&dem), "--paths", s(&paths), "--plots", "false"];
    let whole = run(&d.join("whole"), &base);
    // The slope's far side rises: p = 0.95 and 0.99 are outside the model.
    assert_eq!(whole.code, 2, "{}", whole.stderr);
    let key = |r: &HashMap<String, String>| r["path_id"].clone();
    let mut seen: Vec<String> = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let mut args = base.to_vec();
        args.extend(["--shard", &shard]);
        let part = run(&d.join(format!("shard{k}")), &args);
        assert_eq!(part.code, 2, "{}", part.stderr);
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

/// Every file of a run's folder with its bytes, but the manifest (which
/// records when and how the run was made) and a shard's own files.
fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    files_in(dir, &["runout-run.json", "runout-shard.json", "runout-shard.bin"])
}

fn merge(out: &std::path::Path, dirs: &[std::path::PathBuf]) -> Run {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .arg("merge")
        .args(dirs)
        .arg("--out")
        .arg(out)
        .env("CI", "1")
        .output()
        .unwrap();
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        out: out.to_path_buf(),
    }
}

fn assert_same_run(whole: &Run, merged: &Run) {
    let (a, b) = (files(&whole.out), files(&merged.out));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "the merged run has other files");
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} of the merged run differs from the single run's");
    }
}

/// 3 shards of more paths than one chunk, with a path off the DEM and a
/// duplicate id among them: merged, every file (plots, GeoPackage, report,
/// project) is the single run's, byte for byte, and so is the exit code.
#[test]
fn three_shards_merged_are_the_single_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec { rows: 400, ..DemSpec::default() }, slope);
    let n = runout::app::engine::CHUNK + 30;
    let mut feats: Vec<LineFeature> = (0..n)
        .map(|i| {
            let v = 20.0 + 7.0 * i as f64;
            line(&format!("p{i}"), &[((i % 9) as f64 * 10.0, v), (2000.0, v + 4.0)])
        })
        .collect();
    feats[17] = line("off", &[(10.0, 50.0), (2000.0, 9000.0)]);
    feats[200] = line("p3", &[(10.0, 60.0), (2000.0, 64.0)]);
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &feats);
    let (dem, paths) = (d.join("dem.tif"), d.join("paths.gpkg"));
    let base = ["--dem", s(&dem), "--paths", s(&paths), "--zone-width", "40"];
    let whole = run(&d.join("whole"), &base);
    assert_eq!(whole.code, 2, "bad paths: {}", whole.stderr);
    let shards: Vec<std::path::PathBuf> = (1..=3).map(|k| d.join(format!("shard{k}"))).collect();
    for (k, out) in shards.iter().enumerate() {
        let shard = format!("{}/3", k + 1);
        let threads = if k == 0 { "1" } else { "2" };
        let part = run(out, &[&base[..], &["--shard", &shard, "--threads", threads]].concat());
        assert!(part.code == 0 || part.code == 2, "{}", part.stderr);
        assert!(out.join("runout-shard.bin").exists() && out.join("runout-shard.json").exists());
    }
    // In any order.
    let merged = merge(&d.join("merged"), &[shards[2].clone(), shards[0].clone(), shards[1].clone()]);
    assert_eq!(merged.code, 2, "{}", merged.stderr);
    let counts = |r: &Run| r.stdout.split("; wrote").next().unwrap().split("; merged").next().unwrap().to_string();
    assert_eq!(counts(&merged), counts(&whole));
    assert!(counts(&whole).starts_with(&format!("{n} paths")), "{}", whole.stdout);
    assert_ne!(merged.path("off")["status"], "ok");
    let statuses: Vec<String> =
        merged.csv("paths.csv").into_iter().filter(|r| r["path_id"] == "p3").map(|r| r["status"].clone()).collect();
    assert_eq!(statuses.len(), 2);
    assert!(statuses[0] == "ok" && statuses[1].starts_with("duplicate path id p3"), "{statuses:?}");
    assert_same_run(&whole, &merged);
    let ok = whole.csv("paths.csv").iter().filter(|r| r["status"] == "ok").count();
    assert_eq!(std::fs::read_dir(merged.out.join("profiles")).unwrap().count(), ok);

    // Not the whole of one run: each says what to give.
    let m = merge(&d.join("m1"), &shards[..2]);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("shard 3/3 missing: give the folders of all 3 shards"), "{}", m.stderr);
    let m = merge(&d.join("m2"), &[shards[0].clone(), shards[0].clone(), shards[1].clone()]);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("are both shard 1/3: give each shard once"), "{}", m.stderr);
    let m = merge(&d.join("m3"), std::slice::from_ref(&whole.out));
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("runout-shard.json: not there"), "{}", m.stderr);
    let other = run(&d.join("other"), &[&base[..], &["--shard", "3/3", "--rho", "200"]].concat());
    assert!(other.code == 0 || other.code == 2, "{}", other.stderr);
    let m = merge(&d.join("m4"), &[shards[0].clone(), shards[1].clone(), other.out.clone()]);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("were run with different settings (rho)"), "{}", m.stderr);
    // A shard's results damaged: one byte flipped in the middle.
    let bin = shards[1].join("runout-shard.bin");
    let good = std::fs::read(&bin).unwrap();
    let mut bad = good.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    std::fs::write(&bin, &bad).unwrap();
    let m = merge(&d.join("m6"), &shards);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("runout-shard.bin is damaged"), "{}", m.stderr);
    std::fs::write(&bin, &good).unwrap();
    // Settings edited by hand in every shard's json alike.
    let infos: Vec<std::path::PathBuf> = shards.iter().map(|s| s.join("runout-shard.json")).collect();
    let originals: Vec<String> = infos.iter().map(|i| std::fs::read_to_string(i).unwrap()).collect();
    for (i, text) in infos.iter().zip(&originals) {
        std::fs::write(i, text.replace("\"zone_width\": 40.0", "\"zone_width\": 80.0")).unwrap();
    }
    assert_ne!(std::fs::read_to_string(&infos[0]).unwrap(), originals[0], "the edit took");
    let m = merge(&d.join("m7"), &shards);
    assert_eq!(m.code, 1);
    assert!(
        m.stderr.contains("runout-shard.json is not the manifest its shard wrote (its SHA-256 differs"),
        "{}",
        m.stderr
    );
    // The same edit with each manifest's digest made anew: the settings'
    // own print still finds it.
    let digest_anew = |v: &mut serde_json::Value| {
        use sha2::Digest;
        v["sha256"] = "".into();
        let sum: String = sha2::Sha256::digest(v.to_string()).iter().map(|b| format!("{b:02x}")).collect();
        v["sha256"] = sum.into();
    };
    for i in &infos {
        let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(i).unwrap()).unwrap();
        digest_anew(&mut v);
        std::fs::write(i, v.to_string()).unwrap();
    }
    let m = merge(&d.join("m7"), &shards);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("holds settings other than the ones its shard ran with"), "{}", m.stderr);
    for (i, text) in infos.iter().zip(&originals) {
        std::fs::write(i, text).unwrap();
    }
    // A shard's list of DEM blocks emptied (its digest made anew): its
    // paths read the DEM, so it is refused rather than left unchecked.
    let mut v: serde_json::Value = serde_json::from_str(&originals[1]).unwrap();
    assert!(!v["dem_blocks"].as_array().unwrap().is_empty());
    v["dem_blocks"] = serde_json::json!([]);
    digest_anew(&mut v);
    std::fs::write(&infos[1], v.to_string()).unwrap();
    let m = merge(&d.join("m7"), &shards);
    assert_eq!(m.code, 1);
    assert!(
        m.stderr.contains("its manifest lists no DEM blocks, yet path ") && m.stderr.contains("run the shard again"),
        "{}",
        m.stderr
    );
    std::fs::write(&infos[1], &originals[1]).unwrap();
    // Into one of the shards' folders.
    let m = merge(&shards[0], &shards);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("is one of the shards' folders: merge into a new folder"), "{}", m.stderr);
    assert!(shards[0].join("runout-shard.bin").exists());
    // The DEM changed after the shards ran (one metre higher everywhere).
    write_dem(&dem, &DemSpec { rows: 400, ..DemSpec::default() }, |u, v| slope(u, v) + 1.0);
    let m = merge(&d.join("m8"), &shards);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("(the DEM changed)"), "{}", m.stderr);
    write_dem(&dem, &DemSpec { rows: 400, ..DemSpec::default() }, slope);
    // One cell of the DEM raised 5 m where paths run but the DEM's 5 x 5
    // sample does not look (cell 10, 10, in block 0, 0): the sums of the
    // blocks the shards read find it.
    let raise = |by: f64| {
        let ds = gdal::Dataset::open_ex(
            &dem,
            gdal::DatasetOptions { open_flags: gdal::GdalOpenFlags::GDAL_OF_UPDATE, ..Default::default() },
        )
        .unwrap();
        let mut band = ds.rasterband(1).unwrap();
        let z = band.read_as::<f64>((10, 10), (1, 1), (1, 1), None).unwrap().data()[0];
        band.write((10, 10), (1, 1), &mut gdal::raster::Buffer::new((1, 1), vec![z + by])).unwrap();
    };
    raise(5.0);
    let m = merge(&d.join("m10"), &shards);
    assert_eq!(m.code, 1, "{}", m.stderr);
    assert!(
        m.stderr.contains("is not the one the shards read: its block 0,0 (256 x 256 cells from cell 0,0) differs"),
        "{}",
        m.stderr
    );
    // A shard run again on that DEM, merged with two run on the first: the
    // shards read different DEMs.
    let again = run(&d.join("shard2-again"), &[&base[..], &["--shard", "2/3"]].concat());
    assert!(again.code == 0 || again.code == 2, "{}", again.stderr);
    raise(-5.0);
    let m = merge(&d.join("m11"), &[shards[0].clone(), again.out.clone(), shards[2].clone()]);
    assert_eq!(m.code, 1, "{}", m.stderr);
    assert!(m.stderr.contains("read different DEMs (their block 0,0 of 256 x 256 cells differs)"), "{}", m.stderr);
    // A path moved after the shards ran: same ids, other geometry.
    feats[5] = line("p5", &[(10.0, 55.0), (2000.0, 59.0)]);
    write_lines(&paths, Some(EPSG), &feats);
    let m = merge(&d.join("m9"), &shards);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("(the paths' geometry or attributes changed)"), "{}", m.stderr);
    // The layer changed after the shards ran.
    feats.pop();
    write_lines(&paths, Some(EPSG), &feats);
    let m = merge(&d.join("m5"), &shards);
    assert_eq!(m.code, 1);
    assert!(m.stderr.contains("the paths (their number or ids)"), "{}", m.stderr);
    for m in ["m1", "m2", "m3", "m4", "m5", "m6", "m7", "m8", "m9", "m10", "m11"] {
        assert!(!d.join(m).exists(), "{m}: a merge that fails writes nothing");
    }
}

/// The Gumbel sample on real terrain (avaGar): scenarios that fail (past
/// the path's end) and speeds along every path survive the shards exactly.
#[test]
fn a_merged_sample_run_is_the_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let job = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout-gumbel.toml");
    let whole = run(&d.join("whole"), &[s(&job)]);
    assert_eq!(whole.code, 2, "{}", whole.stderr);
    let failed = whole.csv("runout.csv").iter().filter(|r| r["status"] != "ok").count();
    assert!(failed > 0, "the sample has failed scenarios");
    let shards: Vec<std::path::PathBuf> = (1..=2).map(|k| d.join(format!("shard{k}"))).collect();
    for (k, out) in shards.iter().enumerate() {
        let part = run(out, &[s(&job), "--shard", &format!("{}/2", k + 1)]);
        assert!(part.code == 0 || part.code == 2, "{}", part.stderr);
    }
    let merged = merge(&d.join("merged"), &shards);
    assert_eq!(merged.code, 2, "{}", merged.stderr);
    assert_same_run(&whole, &merged);
}
