//! The bad-input catalogue: one case per kind of hostile input, each with
//! its exit code, the words of its message, and, for fatal errors, the
//! previous run still whole in `--out` afterwards. Also the output folder's
//! guarantees: one whole run, nothing stale, a lock, leftovers removed.

mod trust;
use crate::common::*;
use std::path::{Path, PathBuf};

const T30: f64 = 0.577_350_269_189_625_8;

struct Fixture {
    dir: tempfile::TempDir,
    /// Set in runout's environment for every run.
    env: Vec<(&'static str, &'static str)>,
}

impl Fixture {
    fn new() -> Fixture {
        let dir = tempfile::tempdir().unwrap();
        write_dem(&dir.path().join("dem.tif"), &DemSpec { rows: 200, ..DemSpec::default() }, |u, _| {
            2000.0 - T30 * u.min(1000.0)
        });
        write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &[line("a", &[(20.0, 50.0), (2300.0, 50.0)])]);
        Fixture { dir, env: Vec::new() }
    }

    fn p(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn s(&self, name: &str) -> String {
        s(&self.p(name)).to_string()
    }

    fn base(&self) -> Vec<String> {
        vec!["--dem".into(), self.s("dem.tif"), "--paths".into(), self.s("paths.gpkg")]
    }

    fn run_in(&self, out: &str, args: &[String]) -> Run {
        let a: Vec<&str> = args.iter().map(|a| a.as_str()).collect();
        run_env(&self.p(out), &a, &self.env)
    }

    /// A GeoJSON paths layer written by hand: `features` are the features'
    /// JSON texts.
    fn geojson(&self, name: &str, features: &[String]) -> String {
        let text = format!(
            r#"{{"type":"FeatureCollection","crs":{{"type":"name","properties":{{"name":"urn:ogc:def:crs:EPSG::32632"}}}},"features":[{}]}}"#,
            features.join(",")
        );
        std::fs::write(self.p(name), text).unwrap();
        self.s(name)
    }
}

fn with(base: &[String], extra: &[&str]) -> Vec<String> {
    base.iter().cloned().chain(extra.iter().map(|s| s.to_string())).collect()
}

/// A path feature in GeoJSON along v (local metres), with properties.
fn feature(id: &str, pts: &[(f64, f64)], props: &str) -> String {
    let coords: Vec<String> = pts
        .iter()
        .map(|&(u, v)| {
            let (x, y) = map(u, v);
            format!("[{x},{y}]")
        })
        .collect();
    let sep = if props.is_empty() { "" } else { "," };
    format!(
        r#"{{"type":"Feature","properties":{{"id":"{id}"{sep}{props}}},"geometry":{{"type":"LineString","coordinates":[{}]}}}}"#,
        coords.join(",")
    )
}

/// Every file of a folder with its bytes, sorted.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files_in(dir, &[])
}

/// Nothing of runout's beside `--out` within `secs` seconds: an
/// interrupted run's partial folder is removed by a process of its own
/// after the run has ended.
fn no_leftovers_within(parent: &Path, secs: u64) {
    let started = std::time::Instant::now();
    let stray = || -> Vec<String> {
        std::fs::read_dir(parent)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".runout-") && !n.ends_with(".runout-lock"))
            .collect()
    };
    while !stray().is_empty() && started.elapsed().as_secs() < secs {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let inside: Vec<String> = stray()
        .iter()
        .flat_map(|d| files_in(&parent.join(d), &[]).into_iter().map(move |(n, _)| format!("{d}/{n}")))
        .collect();
    assert!(stray().is_empty(), "left beside --out after {secs} s: {:?}, holding {inside:?}", stray());
}

/// A tmpfs of `size` (mount's "1200k", "64m") mounted at the new folder
/// `dir`, unmounted when the guard goes (the tests run as root, as CI does).
#[cfg(unix)]
struct Tmpfs(PathBuf);

#[cfg(unix)]
impl Tmpfs {
    fn mount(dir: &Path, size: &str) -> Tmpfs {
        std::fs::create_dir(dir).unwrap();
        let mounted = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs", s(dir)])
            .status()
            .is_ok_and(|st| st.success());
        assert!(mounted, "this test mounts a small tmpfs and needs root");
        Tmpfs(dir.to_path_buf())
    }
}

#[cfg(unix)]
impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount").arg(&self.0).status();
    }
}

/// Nothing of runout's but `--out` itself and its lock beside it.
fn no_leftovers(parent: &Path) {
    let hidden: Vec<String> = std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".runout-new-") || n.contains(".runout-old-"))
        .collect();
    assert!(hidden.is_empty(), "leftovers: {hidden:?}");
}

#[test]
fn fatal_inputs_exit_1_with_words_and_keep_the_previous_run() {
    let f = Fixture::new();
    let good = f.run_in("out", &f.base());
    assert_eq!(good.code, 0, "{}", good.stderr);
    let before = snapshot(&f.p("out"));
    assert!(before.iter().any(|(n, _)| n == "runout-run.json"));

    std::fs::create_dir(f.p("a_folder")).unwrap();
    std::fs::write(f.p("empty.tif"), b"").unwrap();
    let empty_layer = f.geojson("none.geojson", &[]);
    std::fs::write(f.p("bad_b.json"), r#"{"gumbel": {"u": 0.1, "b": -1, "n": 9, "r": 0.9, "method": "x"}}"#).unwrap();
    std::fs::write(
        f.p("huge_k1.json"),
        r#"{"gumbel": {"u": 0.1, "b": 0.1, "n": 9, "r": 0.9, "method": "x"}, "regression": {"k1": 1e6, "k2": 0, "k3": 0, "k4": 0, "sd": 1, "r": 0.9, "n": 9, "with_zpp": false}, "inputs": {}}"#,
    )
    .unwrap();
    std::fs::write(f.p("no_gumbel.json"), r#"{"regression": {}}"#).unwrap();
    std::fs::write(
        f.p("job.toml"),
        format!("dem = '{}'\npaths = '{}'\nbeta_angel = 12\n", f.s("dem.tif"), f.s("paths.gpkg")),
    )
    .unwrap();
    let dem = f.s("dem.tif");
    let paths = f.s("paths.gpkg");
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (with(&f.base(), &["--bogus"]), vec!["unexpected argument '--bogus'"]),
        (with(&f.base(), &["--p", "abc"]), vec!["invalid value 'abc'"]),
        (with(&f.base(), &["--p", "0.5,0.9,0.5"]), vec!["--p: probability 0.5 is given twice"]),
        (with(&f.base(), &["--ds", "-1"]), vec!["--ds must be a positive number, not -1"]),
        (with(&f.base(), &["--mu0", "-0.1"]), vec!["--mu0 -0.1 has no physical sense"]),
        (with(&f.base(), &["--threads", "100000"]), vec!["--threads 100000 is more than runout starts"]),
        (with(&f.base(), &["--rho", "1e308"]), vec!["--rho 1e308 kg/m3 has no physical sense: at most 1000 kg/m3"]),
        (
            vec!["--dem".into(), f.s("nothere.tif"), "--paths".into(), paths.clone()],
            vec!["DEM ", "nothere.tif: no such file"],
        ),
        (
            vec!["--dem".into(), f.s("a_folder"), "--paths".into(), paths.clone()],
            vec!["a_folder: holds no raster tiles (.tif, .tiff, .asc, .img, .vrt, .bil)"],
        ),
        (
            vec!["--dem".into(), f.s("empty.tif"), "--paths".into(), paths.clone()],
            vec!["empty.tif: is empty (0 bytes)"],
        ),
        (
            vec!["--dem".into(), dem.clone(), "--paths".into(), f.s("nothere.gpkg")],
            vec!["paths layer ", "nothere.gpkg: no such file"],
        ),
        (vec!["--dem".into(), dem.clone(), "--paths".into(), empty_layer], vec!["none.geojson: holds no features"]),
        (with(&f.base(), &["--id-field", "nope"]), vec!["has no field 'nope' for the id; its fields are id, name"]),
        (with(&f.base(), &["--paths-layer", "other"]), vec!["has no layer 'other'; its layers are layer"]),
        (with(&f.base(), &["--ds", "0.1"]), vec!["--ds 0.1 m is below a tenth of the DEM's 5.00 m cells"]),
        (with(&f.base(), &["--mu0", "1"]), vec!["--mu0 1 has no physical sense"]),
        (with(&f.base(), &["--rho", "5000"]), vec!["--rho 5000 kg/m3 has no physical sense: at most 1000"]),
        (with(&f.base(), &["--line-width", "20000"]), vec!["--line-width 20000 m has no physical sense"]),
        (with(&f.base(), &["--d-air", "1e-320"]), vec!["--d-air 1e-320 underflows", "give 0 for no drag"]),
        (with(&f.base(), &["--n", "1.5"]), vec!["--n must lie between 0 and 1"]),
        (with(&f.base(), &["--u=-0.1", "--b", "0.5", "--p", "0.001"]), vec!["a run-out at or above the top"]),
        (with(&f.base(), &["--range", "western-norway", "--u", "0.1", "--b", "0.1"]), vec!["give one of them"]),
        (with(&f.base(), &["--fit", &f.s("bad_b.json")]), vec!["fit file ", "gumbel.b = -1 is out of range"]),
        (
            with(&f.base(), &["--fit", &f.s("huge_k1.json"), "--model", "ab-fit"]),
            vec!["fit file ", "regression.k1 = 1000000 is out of range for an alpha-beta regression (0 to 2)"],
        ),
        (with(&f.base(), &["--fit", &f.s("no_gumbel.json")]), vec!["has no gumbel.u"]),
        (with(&f.base(), &["--extend-runout=-5"]), vec!["--extend-runout must lie between 0 and 100 000 m"]),
        (vec![f.s("job.toml")], vec!["job file", "unknown field `beta_angel`"]),
    ];
    for (args, words) in &cases {
        let r = f.run_in("out", args);
        assert_eq!(r.code, 1, "{args:?}: exit 1\n{}", r.stderr);
        for w in words {
            assert!(r.stderr.contains(w), "{args:?}: stderr lacks '{w}':\n{}", r.stderr);
        }
        assert!(!r.stderr.contains("NULL pointer"), "{}", r.stderr);
        assert_eq!(snapshot(&f.p("out")), before, "{args:?}: the previous run is not whole");
    }
    no_leftovers(f.dir.path());
    // --help is no error.
    let help = std::process::Command::new(env!("CARGO_BIN_EXE_runout")).args(["run", "--help"]).output().unwrap();
    assert_eq!(help.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&help.stdout).contains("--extend-runout"));
}

#[test]
fn each_bad_path_is_its_own_error_and_the_rest_run() {
    let f = Fixture::new();
    let down = [(20.0, 50.0), (2300.0, 50.0)];
    let layer = f.geojson(
        "paths.geojson",
        &[
            feature("with_mu0", &down, r#""mu0": 0.3, "n": 0.5"#),
            // Lacking mu0 and n while another feature has them: the run's defaults.
            feature("without", &[(20.0, 80.0), (2300.0, 80.0)], ""),
            feature("mu0_too_big", &[(20.0, 110.0), (2300.0, 110.0)], r#""mu0": 1.5"#),
            feature("n_text", &[(20.0, 140.0), (2300.0, 140.0)], r#""n": "steep""#),
            feature("thin", &[(20.0, 170.0), (2300.0, 170.0)], r#""width": -5"#),
            feature("turns_back", &[(20.0, 200.0), (1220.0, 200.0), (920.0, 200.0)], ""),
            feature("winds", &[(20.0, 230.0), (1000.0, 230.0), (1000.0, 250.0), (100.0, 250.0)], ""),
            feature("far_away", &[(20.0, 260.0), (1.0e300, 260.0)], ""),
            // 20 km long on a DEM 2.5 km across: it leaves at its edge, 2480 m on.
            feature("too_long", &[(20.0, 290.0), (20020.0, 290.0)], ""),
            // A geometry GDAL does not know reads as none.
            r#"{"type":"Feature","properties":{"id":"no_shape"},"geometry":{"type":"Nonsense","coordinates":[]}}"#
                .into(),
        ],
    );
    let r = f.run_in("out", &["--dem".into(), f.s("dem.tif"), "--paths".into(), layer]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let status = |id: &str| r.path(id)["status"].clone();
    assert_eq!(status("no_shape"), "feature has no geometry");
    assert!(!r.stderr.contains("ERROR"), "GDAL's words come through runout's own: {}", r.stderr);
    assert_eq!(status("with_mu0"), "ok");
    assert_eq!(status("without"), "ok");
    let ro = r.csv("runout.csv");
    let mu0_n = |id: &str| {
        let row = ro.iter().find(|x| x["path_id"] == id).unwrap();
        (row["mu0"].clone(), row["n"].clone())
    };
    assert_eq!(mu0_n("with_mu0"), ("0.3000".into(), "0.5000".into()));
    // Table I: mu0 0.2, and n 0.5 at beta 30 degrees (not mu0 = n = 0).
    let (mu0, n) = mu0_n("without");
    assert_eq!(mu0, "0.2000");
    assert!((n.parse::<f64>().unwrap() - 0.5).abs() < 0.02, "{n}");
    assert!(status("mu0_too_big").contains("attribute mu0 = 1.5 must lie from 0 up to"), "{}", status("mu0_too_big"));
    assert!(status("n_text").contains("attribute n = 'steep' is not a number"), "{}", status("n_text"));
    assert!(status("thin").contains("attribute width = -5 must be more than 0"), "{}", status("thin"));
    assert!(status("turns_back").contains("turns back on itself by 180 degrees"), "{}", status("turns_back"));
    assert!(status("winds").contains("more than 3 times"), "{}", status("winds"));
    let long = status("too_long");
    let along: f64 = long.split(" m along the path").next().unwrap().rsplit(' ').next().unwrap().parse().unwrap();
    assert!(long.starts_with("path leaves the DEM at") && (along - 2480.0).abs() < 0.5, "{long}");
    let far = status("far_away");
    assert!(far.contains("outside the area where") || far.contains("leaves the DEM"), "{far}");
    // Each error names its path on stderr.
    assert!(r.stderr.contains("error: path turns_back: path turns back"), "{}", r.stderr);
}

#[test]
fn a_multi_layer_source_warns_and_takes_a_layer_by_name() {
    let f = Fixture::new();
    let gpkg = f.p("two.gpkg");
    write_lines(&gpkg, Some(EPSG), &[line("first", &[(20.0, 50.0), (2300.0, 50.0)])]);
    // A second layer in the same GeoPackage.
    {
        use gdal::vector::{FieldDefn, Geometry, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
        let mut ds = gdal::Dataset::open_ex(
            &gpkg,
            gdal::DatasetOptions { open_flags: gdal::GdalOpenFlags::GDAL_OF_UPDATE, ..Default::default() },
        )
        .unwrap();
        let srs = srs(EPSG);
        let layer = ds
            .create_layer(LayerOptions {
                name: "second",
                srs: Some(&srs),
                ty: OGRwkbGeometryType::wkbLineString,
                options: None,
            })
            .unwrap();
        FieldDefn::new("id", OGRFieldType::OFTString).unwrap().add_to_layer(&layer).unwrap();
        let mut g = Geometry::empty(OGRwkbGeometryType::wkbLineString).unwrap();
        for (u, v) in [(20.0, 90.0), (2300.0, 90.0)] {
            g.add_point_2d(map(u, v));
        }
        let mut feat = gdal::vector::Feature::new(layer.defn()).unwrap();
        feat.set_field_string(0, "second_path").unwrap();
        feat.set_geometry(g).unwrap();
        feat.create(&layer).unwrap();
    }
    let base = vec!["--dem".to_string(), f.s("dem.tif"), "--paths".into(), f.s("two.gpkg")];
    let first = f.run_in("first", &base);
    assert_eq!(first.code, 0, "{}", first.stderr);
    assert!(
        first
            .stderr
            .contains("holds 2 layers (layer, second): reading the first, layer; choose one with --paths-layer NAME"),
        "{}",
        first.stderr
    );
    let second = f.run_in("second", &with(&base, &["--paths-layer", "second"]));
    assert_eq!(second.code, 0, "{}", second.stderr);
    assert_eq!(second.csv("paths.csv")[0]["path_id"], "second_path");
}

#[test]
fn the_output_folder_holds_one_whole_run() {
    one_whole_run(Fixture::new());
}

/// The same guarantees where the folder swap is two renames (macOS, the
/// BSDs, Windows; forced here on Linux), with the same outputs.
#[test]
fn the_output_folder_holds_one_whole_run_with_the_portable_fallbacks() {
    let mut f = Fixture::new();
    let native = f.run_in("native", &f.base());
    assert_eq!(native.code, 0, "{}", native.stderr);
    f.env.push(("RUNOUT_PORTABLE_FALLBACKS", "1"));
    let first = f.run_in("again", &f.base());
    assert_eq!(first.code, 0, "{}", first.stderr);
    let before = files_in(&f.p("again"), &["runout-run.json"]);
    // The second run replaces the first by the two renames, and says the same.
    let second = f.run_in("again", &f.base());
    assert_eq!(second.code, 0, "{}", second.stderr);
    assert!(before == files_in(&f.p("again"), &["runout-run.json"]));
    no_leftovers(f.dir.path());
    for csv in ["paths.csv", "runout.csv", "speeds.csv", "profiles.csv"] {
        assert!(std::fs::read(f.p("native").join(csv)).unwrap() == std::fs::read(f.p("again").join(csv)).unwrap());
    }
    one_whole_run(f);
}

fn one_whole_run(f: Fixture) {
    // A run with zone polygons, then one without: nothing stale remains.
    let wide = f.run_in("out", &with(&f.base(), &["--zone-width", "50"]));
    assert_eq!(wide.code, 0, "{}", wide.stderr);
    assert!(f.p("out/speed_zone_polygons.geojson").exists());
    // What a killed run leaves: a partial folder and a previous run aside.
    std::fs::create_dir(f.p(".out.runout-new-99999")).unwrap();
    std::fs::write(f.p(".out.runout-new-99999/speeds.csv"), "path_id\ntrunc").unwrap();
    std::fs::create_dir(f.p(".out.runout-old-99998")).unwrap();
    let narrow = f.run_in("out", &with(&f.base(), &["--plots", "false"]));
    assert_eq!(narrow.code, 0, "{}", narrow.stderr);
    assert!(!f.p("out/speed_zone_polygons.geojson").exists(), "a stale layer of the earlier run");
    assert!(!f.p("out/profiles").exists(), "stale plots of the earlier run");
    no_leftovers(f.dir.path());
    assert!(!f.p(".out.runout-lock").exists(), "no lock file stays beside --out once the run is done");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(f.p("out/runout-run.json")).unwrap()).unwrap();
    let listed: Vec<&str> = manifest["files"].as_array().unwrap().iter().map(|e| e["name"].as_str().unwrap()).collect();
    let on_disk: Vec<String> =
        snapshot(&f.p("out")).into_iter().map(|(n, _)| n).filter(|n| n != "runout-run.json").collect();
    assert_eq!(listed, on_disk, "the manifest lists the run's files");
    assert_eq!(manifest["settings"]["plots"], false);

    // A folder runout did not write is never replaced.
    std::fs::create_dir(f.p("home")).unwrap();
    std::fs::write(f.p("home/thesis.tex"), "years of work").unwrap();
    let refused = f.run_in("home", &f.base());
    assert_eq!(refused.code, 1);
    assert!(refused.stderr.contains("holds files that runout did not write (thesis.tex)"), "{}", refused.stderr);
    assert_eq!(std::fs::read_to_string(f.p("home/thesis.tex")).unwrap(), "years of work");
    // A name too long for the file system, or for runout's hidden folders
    // beside it: exit 1 in words, nothing left.
    for long in ["x".repeat(300), "y".repeat(224)] {
        let r = f.run_in(&long, &f.base());
        assert_eq!(r.code, 1);
        assert!(r.stderr.contains("the folder name is too long for runout's working folders"), "{}", r.stderr);
        assert!(!f.p(&long).exists());
    }
    // One that leaves them room is taken.
    let r = f.run_in(&"z".repeat(223), &f.base());
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn a_second_run_into_a_locked_folder_stops_at_once() {
    let f = Fixture::new();
    let lock =
        std::fs::OpenOptions::new().create(true).truncate(true).write(true).open(f.p(".out.runout-lock")).unwrap();
    lock.lock().unwrap();
    std::fs::write(f.p(".out.runout-lock"), "4242").unwrap();
    let r = f.run_in("out", &f.base());
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("another runout run (process 4242) is writing to"), "{}", r.stderr);
    drop(lock);
    let r = f.run_in("out", &f.base());
    assert_eq!(r.code, 0, "{}", r.stderr);
}

/// A run into `out` that finished, its files, and a run of 1500 paths
/// started into it on `threads` threads: long enough to be signalled
/// while it works (by SIGTERM: Unix).
#[cfg(unix)]
fn a_long_run_over_a_good_one(threads: &str) -> (Fixture, Vec<(String, Vec<u8>)>, std::process::Child) {
    let f = Fixture::new();
    let first = f.run_in("out", &f.base());
    assert_eq!(first.code, 0, "{}", first.stderr);
    let before = snapshot(&f.p("out"));
    let feats: Vec<LineFeature> = (0..1500)
        .map(|i| line(&format!("p{i}"), &[(20.0, 20.0 + 0.6 * i as f64), (2300.0, 25.0 + 0.6 * i as f64)]))
        .collect();
    write_lines(&f.p("many.gpkg"), Some(EPSG), &feats);
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args([
            "run",
            "--dem",
            &f.s("dem.tif"),
            "--paths",
            &f.s("many.gpkg"),
            "--threads",
            threads,
            "--out",
            &f.s("out"),
        ])
        .env("CI", "1")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    (f, before, child)
}

#[cfg(unix)]
#[test]
fn sigterm_removes_the_partial_run_and_keeps_the_previous() {
    let (f, before, child) = a_long_run_over_a_good_one("1");
    // Signal once the run is building its folder (it exists from the start
    // of the run until its end).
    let staging = f.p(&format!(".out.runout-new-{}", child.id()));
    let started = std::time::Instant::now();
    while !staging.exists() && started.elapsed().as_secs() < 30 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(staging.exists(), "the run never began its folder");
    // SAFETY: sending a signal to our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(o.status.code(), Some(1), "signal {:?}: {stderr}", o.status.signal());
    assert!(stderr.contains("interrupted: the partial output was removed"), "{stderr}");
    assert_eq!(snapshot(&f.p("out")), before);
    no_leftovers_within(f.dir.path(), 30);
}

#[test]
fn geojson_geopackage_and_shapefile_give_identical_results() {
    let f = Fixture::new();
    let feats = [
        line("plain", &[(20.0, 50.0), (2300.0, 50.0)]),
        line("own", &[(20.0, 100.0), (2300.0, 100.0)]),
        line("wide", &[(20.0, 150.0), (2300.0, 150.0)]),
    ];
    let values = vec![vec![None, None, None], vec![Some(0.25), Some(0.0), None], vec![None, None, Some(60.0)]];
    let mut outs = Vec::new();
    for ext in ["geojson", "gpkg", "shp"] {
        let layer = f.p(&format!("attrs.{ext}"));
        write_lines_with(&layer, Some(EPSG), &feats, &["mu0", "n", "width"], &values);
        let r = f.run_in(ext, &["--dem".into(), f.s("dem.tif"), "--paths".into(), s(&layer).into()]);
        assert_eq!(r.code, 0, "{ext}: {}", r.stderr);
        outs.push((ext, r));
    }
    let row = |r: &Run, id: &str| r.csv("runout.csv").into_iter().find(|x| x["path_id"] == id).unwrap();
    assert_eq!(row(&outs[0].1, "own")["mu0"], "0.2500");
    assert_eq!(row(&outs[0].1, "plain")["mu0"], "0.2000");
    for file in ["paths.csv", "runout.csv", "speeds.csv", "speed_zone_polygons.geojson"] {
        let a = std::fs::read(outs[0].1.out.join(file)).unwrap();
        for (ext, r) in &outs[1..] {
            assert!(a == std::fs::read(r.out.join(file)).unwrap(), "{file} differs between geojson and {ext}");
        }
    }
}

#[test]
fn a_path_keeps_its_result_when_one_scenario_fails() {
    // The bundled avaGar sample: Gar's alpha - 2 SD line never meets the
    // terrain before the drawn end (AvaFrame finds none either).
    let job = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout.toml");
    let dir = tempfile::tempdir().unwrap();
    let r = run(&dir.path().join("out"), &[s(&job)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let gar = r.path("Gar");
    assert_eq!(gar["status"], "ok");
    let rows: Vec<_> = r.csv("runout.csv").into_iter().filter(|x| x["path_id"] == "Gar").collect();
    assert_eq!(rows.len(), 4, "a row per SD level");
    let by_sd = |sd: &str| rows.iter().find(|x| x["sd"] == sd).unwrap().clone();
    assert_eq!(by_sd("0")["status"], "ok");
    assert!(!by_sd("0")["alpha_deg"].is_empty());
    let m2 = by_sd("-2");
    assert!(m2["status"].contains("never meets the terrain before the end of the path"), "{}", m2["status"]);
    assert!(m2["x_runout_m"].is_empty() && m2["speed_status"].is_empty());
    let failed: usize = gar["runouts_failed"].parse().unwrap();
    assert_eq!(gar["runouts_ok"].parse::<usize>().unwrap() + failed, 4);
    assert!(failed >= 1);

    // The Gumbel sample job: every path ok, each scenario its own status.
    let job = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout-gumbel.toml");
    let r = run(&dir.path().join("gumbel"), &[s(&job)]);
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    assert!(r.csv("paths.csv").iter().all(|p| p["status"] == "ok"), "{:?}", r.csv("paths.csv"));
    let ro = r.csv("runout.csv");
    assert_eq!(ro.len(), 3 * 4);
    assert!(ro.iter().all(|x| x["status"] == "ok"
        || x["status"].contains("past the end of the path")
        || x["status"].contains(": outside the model: ")));
    // Gar's p = 0.5 run-out lies up the far side of the valley, 72 m above
    // its beta point (z 1315 m against 1243 m): outside the model, never ok.
    let gar = r.path("Gar");
    let p05 = ro.iter().find(|x| x["path_id"] == "Gar" && x["scenario"] == "p=0.5").unwrap();
    let rise = num(p05, "z_runout_m") - num(&gar, "z_beta_m");
    assert!((rise - 72.1).abs() < 0.5 && (num(p05, "rise_m") - rise).abs() < 0.011, "{p05:?}");
    assert_eq!(p05["standing"], "outside-model");
    assert!(p05["status"].starts_with("p = 0.5: outside the model: the run-out point lies 72 m above the beta point"));
    assert_eq!(r.code, 2);
    // --extend-runout places the run-outs past the drawn end, and says so.
    let ext = run(&dir.path().join("extended"), &[s(&job), "--extend-runout", "200"]);
    let rows = ext.csv("runout.csv");
    let extended: Vec<_> = rows.iter().filter(|x| !x["extended_m"].is_empty()).collect();
    assert!(!extended.is_empty(), "{rows:?}");
    for x in extended {
        assert!(x["status"] == "ok" || x["standing"] == "outside-model", "{x:?}");
        let e: f64 = x["extended_m"].parse().unwrap();
        assert!(e > 0.0 && e <= 200.0);
    }
}

/// A full disk: exit 1 naming the file and the cause in words, and the
/// previous run whole. The disk is a small tmpfs (the tests run as root,
/// as CI does).
#[cfg(unix)]
#[test]
fn a_full_disk_is_said_in_words_and_keeps_the_previous_run() {
    if !as_root("the full-disk test (it mounts a small tmpfs)") {
        return;
    }
    let f = Fixture::new();
    let disk = f.p("disk");
    let _guard = Tmpfs::mount(&disk, "1200k");
    let small = f.run_in("disk/out", &with(&f.base(), &["--p", "0.5", "--plots", "false"]));
    assert_eq!(small.code, 0, "{}", small.stderr);
    let before = snapshot(&disk.join("out"));
    let feats: Vec<LineFeature> = (0..300)
        .map(|i| line(&format!("p{i}"), &[(20.0, 20.0 + 3.0 * i as f64), (2300.0, 25.0 + 3.0 * i as f64)]))
        .collect();
    write_lines(&f.p("many.gpkg"), Some(EPSG), &feats);
    // With its own GeoPackage thread (the default) and with runout.gpkg
    // written on the one worker (--threads 1).
    for threads in ["0", "1"] {
        let big = f.run_in(
            "disk/out",
            &["--dem".into(), f.s("dem.tif"), "--paths".into(), f.s("many.gpkg"), "--threads".into(), threads.into()],
        );
        assert_eq!(big.code, 1, "--threads {threads}: {}", big.stderr);
        assert!(
            big.stderr.contains("error: cannot write ") && big.stderr.contains(": the disk is full"),
            "--threads {threads}: {}",
            big.stderr
        );
        assert!(
            big.stderr.contains(&format!("{}/", disk.join("out").display())),
            "names the file in --out: {}",
            big.stderr
        );
        assert_eq!(snapshot(&disk.join("out")), before, "--threads {threads}");
        no_leftovers(&disk);
    }
}

/// A profile beyond 10^6 points is refused for that path before anything
/// is allocated for it: here a 1 m DEM, a 0.1 m step and 100 km of
/// extension.
#[test]
fn a_path_too_long_for_its_step_is_its_own_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec { cols: 1200, rows: 100, cell: 1.0, ..DemSpec::default() }, |u, _| {
        1000.0 - T30 * u.min(600.0)
    });
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &[line("long", &[(10.0, 50.0), (1150.0, 50.0)])]);
    let (dem, paths) = (d.join("dem.tif"), d.join("paths.gpkg"));
    let r = run(&d.join("out"), &["--dem", s(&dem), "--paths", s(&paths), "--ds", "0.1", "--extend-runout", "100000"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let st = &r.path("long")["status"];
    assert!(st.contains("profile points (at most 1000000): check its coordinates and --ds"), "{st}");
}

/// One bad cell on a path (docs/science.md section 1): an undeclared nodata value,
/// the float maximum, a spike within the plausible range. The path gets an
/// error naming the cell and the fix, never a result; a path beside it is
/// unharmed; the run is partly done (exit 2).
#[test]
fn terrain_that_cannot_be_is_that_paths_error_naming_the_place() {
    let f = Fixture::new();
    // The fixture's slope, 200 cells by 5 m; paths along v = 50 and v = 500.
    let spec = DemSpec { rows: 200, nodata: None, ..DemSpec::default() };
    let slope = |u: f64| 2000.0 - T30 * u.min(1000.0);
    write_lines(
        &f.p("two.gpkg"),
        Some(EPSG),
        &[line("bad", &[(20.0, 50.0), (2300.0, 50.0)]), line("good", &[(20.0, 500.0), (2300.0, 500.0)])],
    );
    for (value, words) in [
        (-9999.0, vec!["holds -9999, which is no elevation", "gdal_edit -a_nodata -9999"]),
        (f32::MAX as f64, vec!["holds 3.4028234663852886e38, which is no elevation", "gdal_edit -a_nodata"]),
        (-32768.0, vec!["holds -32768", "common nodata value"]),
        (0.0, vec!["over one 10.0 m step", "spike or a hole in the DEM"]),
    ] {
        // The cell at u = 602.5 (column 120) on the bad path's row; 0 is a
        // 1650 m deep pit on the 1650 m slope there: in range, too steep.
        write_dem(&f.p("dem-bad.tif"), &spec, |u, v| {
            if (u - 602.5).abs() < 1.0 && (v - 52.5).abs() < 1.0 {
                value
            } else {
                slope(u)
            }
        });
        let r = f.run_in("out", &["--dem".into(), f.s("dem-bad.tif"), "--paths".into(), f.s("two.gpkg")]);
        assert_eq!(r.code, 2, "{value}: {}", r.stderr);
        let bad = r.path("bad");
        assert!(bad["runouts_ok"].is_empty() || bad["runouts_ok"] == "0", "{value}: {bad:?}");
        for w in &words {
            assert!(bad["status"].contains(w), "{value}: {}", bad["status"]);
        }
        assert!(bad["status"].contains("(500602.5, 5199947.5)") || words[0].contains("step"), "{}", bad["status"]);
        assert_eq!(r.path("good")["status"], "ok", "{value}");
        // One warning for the whole DEM, where its cells hold no elevation.
        let warned = r.stderr.matches("holds 1 cell outside -500 to 9000 m in the tiles the paths cross").count();
        assert_eq!(warned, usize::from(value != 0.0), "{value}: {}", r.stderr);
        if value != 0.0 {
            assert!(r.stderr.contains("the first at (500602.5, 5199947.5)"), "{}", r.stderr);
        }
        assert!(r.csv("runout.csv").iter().filter(|s| s["path_id"] == "bad").all(|s| s["status"] != "ok"));
    }
}

/// `--out` through a symbolic link: the run is swapped in at the target
/// (the link stays a link), and a run through the other name is locked out.
#[cfg(unix)]
#[test]
fn an_out_that_is_a_link_is_run_and_locked_at_its_target() {
    let f = Fixture::new();
    let first = f.run_in("real", &f.base());
    assert_eq!(first.code, 0, "{}", first.stderr);
    std::os::unix::fs::symlink("real", f.p("link")).unwrap();
    let through = f.run_in("link", &with(&f.base(), &["--plots", "false"]));
    assert_eq!(through.code, 0, "{}", through.stderr);
    assert!(std::fs::symlink_metadata(f.p("link")).unwrap().file_type().is_symlink(), "the link is kept");
    let manifest = std::fs::read_to_string(f.p("real/runout-run.json")).unwrap();
    assert!(manifest.contains("\"plots\": false"), "the new run is at the target: {manifest}");
    assert!(!f.p("real/profiles").exists());
    no_leftovers(f.dir.path());
    // The lock is the target's: held by one name, the other waits not.
    let lock =
        std::fs::OpenOptions::new().create(true).truncate(true).write(true).open(f.p(".real.runout-lock")).unwrap();
    lock.lock().unwrap();
    let locked = f.run_in("link", &f.base());
    assert_eq!(locked.code, 1);
    assert!(locked.stderr.contains("another runout run"), "{}", locked.stderr);
}

/// The guard trusts a manifest only when it parses and lists every file:
/// a forged `{}` beside a user's file, a user's note inside an old run,
/// and `run` and `fit` writing over each other's folders are all refused,
/// naming what is in the way, and nothing is deleted.
#[test]
fn only_a_whole_run_of_the_same_kind_is_replaced() {
    let f = Fixture::new();
    // A folder with a forged manifest.
    std::fs::create_dir_all(f.p("docs/sub")).unwrap();
    std::fs::write(f.p("docs/runout-run.json"), "{}").unwrap();
    std::fs::write(f.p("docs/sub/important.txt"), "mine").unwrap();
    let r = f.run_in("docs", &f.base());
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("holds files that runout did not write (runout-run.json, sub/important.txt)"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read_to_string(f.p("docs/sub/important.txt")).unwrap(), "mine");
    assert!(!f.p(".docs.runout-lock").exists(), "a refused run leaves no lock file");
    // A user's note added to a run folder.
    assert_eq!(f.run_in("out", &f.base()).code, 0);
    std::fs::write(f.p("out/notes.txt"), "field notes").unwrap();
    let r = f.run_in("out", &f.base());
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("holds files its run did not write (notes.txt)"), "{}", r.stderr);
    assert_eq!(std::fs::read_to_string(f.p("out/notes.txt")).unwrap(), "field notes");
    std::fs::remove_file(f.p("out/notes.txt")).unwrap();
    // A fit into a run's folder, and a run into a fit's.
    let fit = |out: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
            .args(["fit", "--dem", &f.s("dem.tif"), "--paths", &f.s("paths.gpkg"), "--runouts", &f.s("paths.gpkg")])
            .args(["--out", &f.s(out)])
            .env("CI", "1")
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let before = snapshot(&f.p("out"));
    let (code, stderr) = fit("out");
    assert_eq!(code, Some(1));
    assert!(stderr.contains("holds the output of `runout run`, and `runout fit` replaces only its own"), "{stderr}");
    assert_eq!(snapshot(&f.p("out")), before);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(f.p("out/runout-run.json")).unwrap()).unwrap();
    assert_eq!(manifest["kind"], "run");
    let mut as_fit = manifest.clone();
    as_fit["kind"] = "fit".into();
    std::fs::write(f.p("out/runout-run.json"), as_fit.to_string()).unwrap();
    let r = f.run_in("out", &f.base());
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("holds the output of `runout fit`, and `runout run` replaces only its own"),
        "{}",
        r.stderr
    );
}

/// With no job and no inputs, the sample runs where it is found from the
/// current folder, never from where the binary was built.
#[test]
fn no_job_runs_the_sample_only_from_its_own_folder() {
    let f = Fixture::new();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["run", "--out", &f.s("out")])
        .current_dir(f.dir.path())
        .env("CI", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("the sample job samples/avakot/runout.toml is not in this folder"), "{stderr}");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["run", "--out", &f.s("sample"), "--progress", "off"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("CI", "1")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(f.p("sample/runout.qgs").exists());
}

/// A DEM whose cells cannot be read at all (a VRT whose source is gone),
/// or that holds more than one band, stops the run before anything is
/// written (exit 1), and the previous run stays.
#[test]
fn a_dem_that_cannot_serve_is_fatal_before_anything_is_written() {
    let f = Fixture::new();
    assert_eq!(f.run_in("out", &f.base()).code, 0);
    let before = snapshot(&f.p("out"));
    let dem = gdal::Dataset::open(f.p("dem.tif")).unwrap();
    let (cols, rows) = dem.raster_size();
    let gt = dem.geo_transform().unwrap();
    let wkt = dem.spatial_ref().unwrap().to_wkt().unwrap().replace('"', "&quot;");
    let band = |n: usize| {
        format!(
            r#"<VRTRasterBand dataType="Float32" band="{n}"><SimpleSource><SourceFilename relativeToVRT="1">gone.tif</SourceFilename><SourceBand>1</SourceBand></SimpleSource></VRTRasterBand>"#
        )
    };
    let vrt = |bands: usize| {
        format!(
            r#"<VRTDataset rasterXSize="{cols}" rasterYSize="{rows}"><SRS>{wkt}</SRS><GeoTransform>{}, {}, 0, {}, 0, {}</GeoTransform>{}</VRTDataset>"#,
            gt[0],
            gt[1],
            gt[3],
            gt[5],
            (1..=bands).map(band).collect::<String>()
        )
    };
    std::fs::write(f.p("gone.vrt"), vrt(1)).unwrap();
    let args = vec!["--dem".to_string(), f.s("gone.vrt"), "--paths".into(), f.s("paths.gpkg")];
    let r = f.run_in("out", &args);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains(&format!("error: DEM {}: its cells cannot be read", f.s("gone.vrt"))), "{}", r.stderr);
    assert_eq!(snapshot(&f.p("out")), before);
    // Three bands: which holds the elevations is the user's to say.
    let mut three = gdal::DriverManager::get_driver_by_name("GTiff")
        .unwrap()
        .create_with_band_type::<f32, _>(f.p("rgb.tif"), 4, 4, 3)
        .unwrap();
    three.set_geo_transform(&gt).unwrap();
    three.set_spatial_ref(&dem.spatial_ref().unwrap()).unwrap();
    drop(three);
    let r = f.run_in("out", &["--dem".to_string(), f.s("rgb.tif"), "--paths".into(), f.s("paths.gpkg")]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("has 3 bands, and a DEM has one"), "{}", r.stderr);
    assert_eq!(snapshot(&f.p("out")), before);
    // A text grid, read through a tiled copy, with no temporary folder to
    // put it in: the folder is named, and TMPDIR.
    let asc = gdal::DriverManager::get_driver_by_name("AAIGrid").unwrap();
    dem.create_copy(&asc, f.p("dem.asc"), &gdal::raster::RasterCreationOptions::new()).unwrap();
    let missing = f.p("no-such-tmp");
    let mut env = f.env.clone();
    // The variable std's temp_dir reads first.
    env.push((if cfg!(windows) { "TMP" } else { "TMPDIR" }, missing.to_str().unwrap()));
    let r = run_env(&f.p("out"), &["--dem", &f.s("dem.asc"), "--paths", &f.s("paths.gpkg")], &env);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let words =
        format!("error: DEM {}: could not be copied into a tiled GeoTIFF in {}", f.s("dem.asc"), missing.display());
    let variable = if cfg!(windows) { "(TMP or TEMP)" } else { "(TMPDIR)" };
    assert!(r.stderr.contains(&words) && r.stderr.contains(variable), "{}", r.stderr);
    assert_eq!(snapshot(&f.p("out")), before);
    no_leftovers(f.dir.path());
}

/// SIGTERM late in a run, while plots and the GeoPackage are written: the
/// partial folder goes whole (no `...-removing` left), the last words are
/// "interrupted", and no writer's failure is said before them.
#[cfg(unix)]
#[test]
fn a_late_sigterm_leaves_nothing_and_says_interrupted() {
    let (f, before, child) = a_long_run_over_a_good_one("2");
    // Signal once a good part of the plots is written.
    let plots = f.p(&format!(".out.runout-new-{}", child.id())).join("profiles");
    let started = std::time::Instant::now();
    let count = || std::fs::read_dir(&plots).map(|d| d.count()).unwrap_or(0);
    while count() < 300 && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    assert!(count() >= 300, "the run never got to its plots");
    // SAFETY: sending a signal to our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "only the last word: {stderr}");
    assert!(lines[0].starts_with("error: interrupted: the partial output was removed"), "{stderr}");
    assert_eq!(snapshot(&f.p("out")), before);
    no_leftovers_within(f.dir.path(), 30);
    assert!(!f.p(".out.runout-lock").exists(), "the lock removed");
}

/// `--out` at a mount point (a container's volume at /out) cannot be
/// swapped whole: refused with the sub-folder to use, before anything is
/// written; the sub-folder works.
#[cfg(unix)]
#[test]
fn an_out_at_a_mount_point_is_refused_with_the_sub_folder_to_use() {
    if !as_root("the mount-point test (it mounts a tmpfs)") {
        return;
    }
    let f = Fixture::new();
    let volume = f.p("volume");
    let _guard = Tmpfs::mount(&volume, "64m");
    let r = f.run_in("volume", &f.base());
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("is a mount point") && r.stderr.contains("volume/run"), "{}", r.stderr);
    assert_eq!(std::fs::read_dir(&volume).unwrap().count(), 0, "nothing written in it");
    let inside = f.run_in("volume/run", &f.base());
    assert_eq!(inside.code, 0, "{}", inside.stderr);
    assert!(volume.join("run/runout.qgs").exists());
}

/// Ids and names a spreadsheet would run as formulas are written behind a
/// `'` in the CSV files, and as given everywhere else.
#[test]
fn csv_text_a_spreadsheet_would_run_is_defused() {
    let f = Fixture::new();
    let down = [(20.0, 50.0), (2300.0, 50.0)];
    let layer = f.geojson(
        "paths.geojson",
        &[
            feature("=HYPERLINK(\\\"http://x\\\")", &down, r#""name": "@SUM(1+1)""#),
            feature("plain", &[(20.0, 90.0), (2300.0, 90.0)], r#""name": "-2+3""#),
        ],
    );
    let r = f.run_in("out", &["--dem".into(), f.s("dem.tif"), "--paths".into(), layer]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let paths = std::fs::read_to_string(r.out.join("paths.csv")).unwrap();
    assert!(paths.contains("\"'=HYPERLINK(\"\"http://x\"\")\",'@SUM(1+1)"), "{paths}");
    assert!(paths.contains("plain,'-2+3"), "{paths}");
    let runout = std::fs::read_to_string(r.out.join("runout.csv")).unwrap();
    assert!(runout.lines().skip(1).all(|l| !l.starts_with('=')), "{runout}");
    // The map layers keep the text as given.
    let geojson = std::fs::read_to_string(r.out.join("beta_points.geojson")).unwrap();
    assert!(
        geojson.contains(r#""path_id":"=HYPERLINK(\"http://x\")""#) && geojson.contains(r#""name":"@SUM(1+1)""#),
        "{geojson}"
    );
}

/// A feature without an id takes its feature id; where another feature's
/// own id is that number, the fallback is named `fid-N` rather than taken
/// for a duplicate.
#[test]
fn a_feature_id_fallback_does_not_pass_for_another_paths_id() {
    let f = Fixture::new();
    let no_id = |v: f64| {
        let (x0, y0) = map(20.0, v);
        let (x1, y1) = map(2300.0, v);
        format!(
            r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"LineString","coordinates":[[{x0},{y0}],[{x1},{y1}]]}}}}"#
        )
    };
    // GDAL numbers GeoJSON features from 0: the third is feature 2.
    let layer = f.geojson(
        "paths.geojson",
        &[
            feature("2", &[(20.0, 50.0), (2300.0, 50.0)], ""),
            feature("b", &[(20.0, 80.0), (2300.0, 80.0)], ""),
            no_id(110.0),
        ],
    );
    let r = f.run_in("out", &["--dem".into(), f.s("dem.tif"), "--paths".into(), layer]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let ids: Vec<String> = r.csv("paths.csv").into_iter().map(|row| row["path_id"].clone()).collect();
    assert_eq!(ids, ["2", "b", "fid-2"]);
}

/// A path of more vertices than `MAX_VERTICES` is its own error, counted
/// before its vertices are read; the other paths run.
#[test]
fn a_path_of_too_many_vertices_is_its_error() {
    let f = Fixture::new();
    let n = runout::io::input::paths::MAX_VERTICES + 1;
    let dense: Vec<(f64, f64)> = (0..n).map(|k| (20.0 + 2280.0 * k as f64 / (n - 1) as f64, 50.0)).collect();
    write_lines(
        &f.p("dense.gpkg"),
        Some(EPSG),
        &[line("dense", &dense), line("plain", &[(20.0, 90.0), (2300.0, 90.0)])],
    );
    let r = f.run_in(
        "out",
        &["--dem".into(), f.s("dem.tif"), "--paths".into(), f.s("dense.gpkg"), "--plots".into(), "false".into()],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(
        r.path("dense")["status"],
        format!("line has {n} vertices, more than the {} a path may have: simplify it (ogr2ogr -simplify 0.5)", n - 1)
    );
    assert_eq!(r.path("plain")["status"], "ok");
}

/// Item 12: two split points that both lie nearest one path are that
/// path's error, naming both; the other paths run. A path keeps its own
/// split point where another path's lies within reach (paths that cross),
/// and a path with none of its own takes the one of the track it shares.
#[test]
fn two_split_points_on_one_path_are_its_error_naming_both() {
    let f = Fixture::new();
    // a and b run parallel 120 m apart; c climbs across from v = 100 to 180;
    // d runs 6 m beside b (a shared track) with no split point of its own.
    write_lines(
        &f.p("paths.gpkg"),
        Some(EPSG),
        &[
            line("a", &[(20.0, 40.0), (2300.0, 40.0)]),
            line("b", &[(20.0, 160.0), (2300.0, 160.0)]),
            line("c", &[(20.0, 100.0), (2300.0, 180.0)]),
            line("d", &[(20.0, 166.0), (2300.0, 166.0)]),
        ],
    );
    write_points(
        &f.p("split.gpkg"),
        Some(EPSG),
        &[
            ("a1", map(1100.0, 40.0)),
            ("a2", map(1300.0, 41.0)),
            ("b1", map(1200.0, 160.0)),
            // On c, 900 m along; b's point lies 19 m from c, within reach.
            ("c1", map(900.0, 100.0 + 80.0 * 880.0 / 2280.0)),
        ],
    );
    let r = f.run_in("out", &with(&f.base(), &["--split-points", &f.s("split.gpkg")]));
    assert_eq!(r.code, 2, "{}", r.stderr);
    let words = "path a (path a): two split points lie nearest this path, a1 at (";
    assert!(r.stderr.contains(words) && r.stderr.contains(") and a2 at ("), "{}", r.stderr);
    assert!(r.stderr.contains("a path has one; remove one"), "{}", r.stderr);
    let paths = r.csv("paths.csv");
    let row = |id: &str| paths.iter().find(|p| p["path_id"] == id).unwrap().clone();
    assert!(row("a")["status"].starts_with("two split points"), "{:?}", row("a"));
    // b's own point, 1180 m from its top; d shares it (projected onto d).
    assert!((num(&row("b"), "x_split_m") - 1180.0).abs() < 0.5, "{:?}", row("b"));
    assert!((num(&row("d"), "x_split_m") - 1180.0).abs() < 0.5, "{:?}", row("d"));
    // c keeps its own, 880.5 m along it, not b's at 1180.
    let along_c = (880.0f64.powi(2) + (80.0 * 880.0 / 2280.0f64).powi(2)).sqrt();
    assert!((num(&row("c"), "x_split_m") - along_c).abs() < 0.5, "{:?}", row("c"));
}

/// Item 13: ids are kept as given or refused: an integer id beyond 64 bits
/// (which GDAL 3.6 reads as 9223372036854775807, GDAL 3.12 as a real
/// number short of its digits) and a NUL inside a GeoJSON
/// text (where GDAL cuts an id or name short) stop the run before anything
/// is written, saying what to do; a 20-digit id given as text is kept.
#[test]
fn ids_beyond_64_bits_and_nul_characters_are_refused_not_altered() {
    let f = Fixture::new();
    let line = |id: &str| {
        feature(id, &[(20.0, 50.0), (2300.0, 50.0)], "").replace(&format!("\"id\":\"{id}\""), &format!("\"id\":{id}"))
    };
    let big = f.geojson("big.geojson", &[line("123456789012345678901234567890")]);
    let r = f.run_in("big-out", &with(&[], &["--dem", &f.s("dem.tif"), "--paths", &big]));
    assert_eq!(r.code, 1, "{}", r.stderr);
    // GDAL 3.6 clamps the integer to its largest; GDAL 3.12 reads it as a
    // real number, 1.23456789012346e+29: either way the id is refused.
    let clamped = r.stderr.contains("holds the path id 9223372036854775807 (feature 0)");
    let real = r.stderr.contains("holds the path id 1.23456789012346e+29 (feature 0), a number too large");
    assert!(clamped || real, "{}", r.stderr);
    assert!(r.stderr.contains("store them as text"), "{}", r.stderr);
    assert!(!f.p("big-out").exists(), "nothing written");

    // Not "nul.geojson": Windows keeps NUL (with any extension) for a device.
    let nul = f.geojson("nul-id.geojson", &[feature("Gar\\u0000two", &[(20.0, 50.0), (2300.0, 50.0)], "")]);
    let r = f.run_in("nul-out", &with(&[], &["--dem", &f.s("dem.tif"), "--paths", &nul]));
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("holds a NUL character (\\u0000) at byte "), "{}", r.stderr);
    assert!(!f.p("nul-out").exists(), "nothing written");

    let text =
        f.geojson("text.geojson", &[feature("123456789012345678901234567890", &[(20.0, 50.0), (2300.0, 50.0)], "")]);
    let r = f.run_in("text-out", &with(&[], &["--dem", &f.s("dem.tif"), "--paths", &text]));
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    assert_eq!(r.csv("paths.csv")[0]["path_id"], "123456789012345678901234567890");
}

/// Item 14: GeoJSON (RFC 7946, in longitude and latitude) cuts a polygon
/// that crosses the antimeridian there, as it cuts lines: a path in UTM
/// zone 60 whose track crosses 180 degrees gets zone polygons whose pieces
/// each keep to one side, meeting at +-180, none spanning the map.
#[test]
fn zone_polygons_across_the_antimeridian_are_cut_there() {
    let dir = tempfile::tempdir().unwrap();
    let at = reproject(&[(180.0, 60.0)], 4326, 32660)[0];
    let (x0, y0) = (at.0 - 1250.0, at.1 + 200.0);
    let driver = gdal::DriverManager::get_driver_by_name("GTiff").unwrap();
    let mut ds = driver.create_with_band_type::<f64, _>(dir.path().join("dem.tif"), 500, 80, 1).unwrap();
    ds.set_geo_transform(&[x0, 5.0, 0.0, y0, 0.0, -5.0]).unwrap();
    ds.set_spatial_ref(&srs(32660)).unwrap();
    let z: Vec<f64> =
        (0..80).flat_map(|_| (0..500).map(|c| 2000.0 - T30 * ((c as f64 + 0.5) * 5.0).min(1000.0))).collect();
    ds.rasterband(1).unwrap().write((0, 0), (500, 80), &mut gdal::raster::Buffer::new((500, 80), z)).unwrap();
    drop(ds);
    let path = LineFeature {
        id: "dateline".into(),
        name: String::new(),
        parts: vec![vec![(x0 + 20.0, y0 - 200.0), (x0 + 2300.0, y0 - 200.0)]],
    };
    write_lines(&dir.path().join("paths.gpkg"), Some(32660), &[path]);
    let dem = dir.path().join("dem.tif");
    let paths = dir.path().join("paths.gpkg");
    let r = run(
        &dir.path().join("out"),
        &["--dem", s(&dem), "--paths", s(&paths), "--zone-width", "60", "--plots", "false"],
    );
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    let mut at_the_meridian = 0;
    for layer in ["speed_zone_polygons", "pressure_envelope_polygons"] {
        let text = std::fs::read_to_string(r.out.join(format!("{layer}.geojson"))).unwrap();
        let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        for f in doc["features"].as_array().unwrap() {
            assert_eq!(f["geometry"]["type"], "MultiPolygon");
            for polygon in f["geometry"]["coordinates"].as_array().unwrap() {
                let lons: Vec<f64> = polygon[0].as_array().unwrap().iter().map(|p| p[0].as_f64().unwrap()).collect();
                let (lo, hi) = lons.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
                assert!((-180.0..=180.0).contains(&lo) && (-180.0..=180.0).contains(&hi), "{layer}: {lons:?}");
                assert!(hi - lo < 1.0, "{layer}: a polygon across the map, {lo} to {hi}");
                at_the_meridian += lons.iter().filter(|l| l.abs() == 180.0).count().min(1);
            }
        }
    }
    assert!(at_the_meridian >= 4, "pieces meet at +-180 in both layers ({at_the_meridian})");
}

/// Item 11: a GeoJSON feature larger than GDAL's reader takes is said so,
/// with the ways out, not "not a vector format GDAL reads" (GDAL's limit
/// lowered to 1 MB here so that a feature of 2 MB exceeds it).
#[test]
fn a_feature_too_large_for_gdal_is_named_so() {
    let mut f = Fixture::new();
    f.env.push(("OGR_GEOJSON_MAX_OBJ_SIZE", "1"));
    let pts: Vec<(f64, f64)> = (0..90_000).map(|i| (20.0 + i as f64 * 0.025, 50.0 + (i % 7) as f64 * 0.013)).collect();
    let big = f.geojson("big.geojson", &[feature("big", &pts, "")]);
    assert!(std::fs::metadata(&big).unwrap().len() > 1_500_000);
    let r = f.run_in("out", &with(&[], &["--dem", &f.s("dem.tif"), "--paths", &big]));
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("holds a feature larger than GDAL's GeoJSON reader takes"), "{}", r.stderr);
    assert!(r.stderr.contains("ogr2ogr -simplify") && !r.stderr.contains("not a vector format"), "{}", r.stderr);
}
