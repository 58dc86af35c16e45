//! The bundled build (`--features bundled`): a folder written by `runout
//! dist` runs in a root that holds nothing but that folder and the system
//! libraries `ldd` names (the C and C++ runtimes: no GDAL, PROJ, SQLite,
//! curl, OpenSSL or zlib), and gives
//! the system-GDAL build's CSVs byte for byte, on the sample and on a tiled
//! DEM. The plugin's zip made `--with-binary` runs the sample in QGIS with
//! no runout on PATH.
//!
//! The system build's binary is `RUNOUT_SYSTEM_BINARY`, else
//! `target/debug/runout` or `target/release/runout` of this checkout (the
//! README's test command builds it first). The root needs chroot, so root:
//! as another user the tests say so and pass, and under `CI=true` fail.

#![cfg(all(feature = "bundled", unix))]

mod wheel;
mod windows;

use crate::common;
use crate::common::{as_root, cut_tiles, qgis_present, s, QGIS_PYTHON};
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_runout");

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The system build's binary, for the comparison.
fn system_binary() -> PathBuf {
    if let Some(p) = std::env::var_os("RUNOUT_SYSTEM_BINARY") {
        return PathBuf::from(p);
    }
    let found = ["target/debug/runout", "target/release/runout"].iter().map(|p| repo().join(p)).find(|p| p.is_file());
    found.unwrap_or_else(|| {
        panic!("no system-GDAL build to compare with: run `cargo build` (or set RUNOUT_SYSTEM_BINARY) first")
    })
}

/// The shared libraries `ldd` lists for `exe`, with the loader.
fn shared_libraries(exe: &Path) -> Vec<PathBuf> {
    let o = Command::new("ldd").arg(exe).output().expect("ldd runs");
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    text.lines().filter_map(|l| l.split_whitespace().find(|w| w.starts_with('/'))).map(PathBuf::from).collect()
}

/// A root holding the dist folder in /opt/runout, the libraries and their
/// loader at their paths, and /work for the inputs and outputs.
fn make_root(root: &Path) -> Vec<PathBuf> {
    let o = Command::new(BIN).args(["dist", "--out"]).arg(root.join("opt/runout")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let exe = root.join("opt/runout/runout");
    assert!(root.join("opt/runout/share/proj/proj.db").is_file());
    assert!(root.join("opt/runout/share/gdal/gdalvrt.xsd").is_file());
    let libs = shared_libraries(&exe);
    for lib in &libs {
        let name = lib.file_name().unwrap().to_string_lossy().to_lowercase();
        for banned in ["gdal", "proj", "sqlite", "geos", "curl", "ssl", "crypto", "tiff", "libz."] {
            assert!(!name.contains(banned), "the bundled binary links {} from the system", lib.display());
        }
        let at = root.join(lib.strip_prefix("/").unwrap());
        std::fs::create_dir_all(at.parent().unwrap()).unwrap();
        std::fs::copy(lib, &at).unwrap();
    }
    std::fs::create_dir_all(root.join("work")).unwrap();
    libs
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Runs the dist folder's runout inside the root; `args` use the root's
/// paths.
fn in_root(root: &Path, args: &[&str]) -> std::process::Output {
    in_root_as(root, "/opt/runout/runout", args)
}

/// As `in_root`, the executable at `exe` (in the root). Nothing of this
/// process's environment goes in.
fn in_root_as(root: &Path, exe: &str, args: &[&str]) -> std::process::Output {
    Command::new(chroot()).arg(root).arg(exe).args(args).env_clear().env("CI", "1").output().unwrap()
}

/// The chroot command (coreutils), found before the environment is cleared.
fn chroot() -> PathBuf {
    ["/usr/sbin/chroot", "/usr/bin/chroot", "/sbin/chroot"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())
        .expect("chroot (coreutils) is installed")
}

/// Every CSV the two runs wrote, byte for byte.
fn same_csvs(bundled: &Path, system: &Path) -> usize {
    let csvs: Vec<_> = std::fs::read_dir(system)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    assert!(csvs.len() >= 4, "{csvs:?}");
    for name in &csvs {
        let (a, b) = (std::fs::read(bundled.join(name)).unwrap(), std::fs::read(system.join(name)).unwrap());
        assert!(a == b, "{name} differs between the bundled and the system build");
    }
    csvs.len()
}

#[test]
fn version_names_the_bundled_libraries() {
    let o = Command::new(BIN).arg("--version").output().unwrap();
    let v = String::from_utf8_lossy(&o.stdout);
    assert!(v.starts_with(&format!("runout {} (GDAL 3.12.", env!("CARGO_PKG_VERSION"))), "{v}");
    assert!(v.contains("PROJ 9.6.") && v.contains("bundled build"), "{v}");
}

#[test]
fn the_dist_folder_runs_in_a_root_without_gdal_and_matches_the_system_build() {
    if !as_root("the bundled build's root-folder test (chroot)") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("root");
    let libs = make_root(&root);
    assert!(libs.iter().any(|l| l.to_string_lossy().contains("libc.so")), "{libs:?}");

    let v = in_root(&root, &["--version"]);
    assert!(String::from_utf8_lossy(&v.stdout).contains("GDAL 3.12."), "{v:?}");

    // The sample job, from its folder; the system build on a copy of it.
    copy_dir(&repo().join("samples/avakot"), &root.join("work/avakot"));
    let o = in_root(&root, &["run", "/work/avakot/runout.toml", "--out", "/work/sample", "--progress", "off"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    // Neither PROJ nor GDAL misses a data file (GDAL would say "Warning 3:
    // Cannot find tms_NZTM2000.json (GDAL_DATA is not defined)").
    assert!(!stderr.contains("proj.db") && !stderr.contains("ERROR") && !stderr.contains("Warning"), "{stderr}");
    let sys_out = tmp.path().join("system-sample");
    let so = Command::new(system_binary())
        .args(["run", s(&root.join("work/avakot/runout.toml")), "--out", s(&sys_out), "--progress", "off"])
        .output()
        .unwrap();
    assert_eq!(so.status.code(), Some(0), "{}", String::from_utf8_lossy(&so.stderr));
    same_csvs(&root.join("work/sample"), &sys_out);
    // Its GeoPackage is one that QGIS 3.22's GDAL 3.6 reads as a version it knows.
    let gpkg = std::fs::read(root.join("work/sample/runout.gpkg")).unwrap();
    assert_eq!(&gpkg[68..72], b"GPKG", "application_id");
    let user_version = u32::from_be_bytes(gpkg[60..64].try_into().unwrap());
    assert_eq!(user_version, 10200, "GeoPackage 1.2");

    // A tiled DEM (a folder of tiles, mosaicked by GDAL's VRT driver), with
    // the sample's paths given in another CRS (reprojected by PROJ).
    let tiles = root.join("work/tiles");
    cut_tiles(&repo().join("samples/avakot/dem.tif"), &tiles, 2);
    let args = |out: &str, tiles: &str, avakot: &str| -> Vec<String> {
        [
            "run",
            "--dem",
            tiles,
            "--paths",
            &format!("{avakot}/paths.geojson"),
            "--split-points",
            &format!("{avakot}/split_points.geojson"),
            "--model",
            "ab-austria",
            "--zone-width",
            "80",
            "--out",
            out,
            "--progress",
            "off",
        ]
        .iter()
        .map(|a| a.to_string())
        .collect()
    };
    // The executable in bin/, its share/ one folder up: found too.
    std::fs::create_dir_all(root.join("opt/runout/bin")).unwrap();
    std::fs::copy(root.join("opt/runout/runout"), root.join("opt/runout/bin/runout")).unwrap();
    let a = args("/work/tiled", "/work/tiles", "/work/avakot");
    let o = in_root_as(&root, "/opt/runout/bin/runout", &a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!String::from_utf8_lossy(&o.stderr).contains("Warning"), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let sys_tiled = tmp.path().join("system-tiled");
    let a = args(s(&sys_tiled), s(&tiles), s(&root.join("work/avakot")));
    let so = Command::new(system_binary()).args(&a).output().unwrap();
    assert_eq!(so.status.code(), Some(0), "{}", String::from_utf8_lossy(&so.stderr));
    same_csvs(&root.join("work/tiled"), &sys_tiled);

    // Copied without its data folder, the binary says what is missing and
    // how to make it.
    std::fs::create_dir_all(root.join("bare")).unwrap();
    std::fs::copy(root.join("opt/runout/runout"), root.join("bare/runout")).unwrap();
    let o = in_root_as(
        &root,
        "/bare/runout",
        &["run", "/work/avakot/runout.toml", "--out", "/work/bare", "--progress", "off"],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("PROJ's database is not beside this runout") && stderr.contains("runout dist --out DIR"),
        "{stderr}"
    );
    assert!(std::fs::read_to_string(root.join("work/tiled/dem.vrt")).unwrap().contains("tile_00.tif"));
}

/// The plugin's zip with the binary, installed into a QGIS profile of the
/// test's own, runs the sample with no runout on PATH and none set.
#[test]
fn the_plugin_zip_with_the_binary_runs_in_qgis_with_nothing_else_installed() {
    if !qgis_present() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let o = Command::new(BIN).args(["qgis-plugin", "--with-binary", "--out"]).arg(tmp.path()).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let zip = tmp.path().join(format!("runout_processing-{}.zip", runout::io::gdal_env::platform()));
    let work = tmp.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let o = Command::new(QGIS_PYTHON)
        .arg(repo().join("tests/qgis/check_plugin_binary.py"))
        .arg(&zip)
        .arg(repo().join("samples/avakot"))
        .arg(&work)
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", &work)
        .env("PATH", "/usr/bin:/bin")
        .output()
        .unwrap();
    let c = common::qgis_report(&work, &o);
    assert_eq!(c["runout_on_path"], false, "the test's PATH has no runout");
    assert!(c["binary"].as_str().unwrap().contains("the plugin's own runout"), "{}", c["binary"]);
    assert!(c["version"].as_str().unwrap().contains("GDAL 3.12."), "{}", c["version"]);
    assert!(c["error"].is_null(), "{}", c["error"]);
    assert_eq!(c["result"]["EXIT_CODE"], 0, "{}", c["result"]);
    let paths = common::read_csv(&work.join("out/paths.csv"));
    assert_eq!(paths.len(), 1);
    assert_eq!(paths[0]["status"], "ok");
    // The test's QGIS profile is its own: the user's is never touched.
    assert!(work.join("profile").is_dir());
}

/// `runout dist --out`: the folder written aside and moved into place
/// whole; a dist folder written before is replaced, a folder of the
/// user's is refused untouched, and a file is said to be one.
#[test]
fn a_dist_folder_is_written_whole_and_never_over_the_users_files() {
    let tmp = tempfile::tempdir().unwrap();
    let dist = |out: &Path| {
        let o = Command::new(BIN).args(["dist", "--out"]).arg(out).output().unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let out = tmp.path().join("runout-dist");
    assert_eq!(dist(&out).0, Some(0));
    assert!(out.join("runout").is_file() && out.join("share/proj/proj.db").is_file());
    // Again over it: replaced whole, nothing left beside it.
    let (code, stderr) = dist(&out);
    assert_eq!(code, Some(0), "{stderr}");
    let names: Vec<String> =
        std::fs::read_dir(tmp.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["runout-dist"], "nothing beside it");
    // A folder holding the user's files.
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "mine").unwrap();
    let (code, stderr) = dist(&mine);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("holds files that runout did not write there"), "{stderr}");
    assert_eq!(std::fs::read_to_string(mine.join("notes.txt")).unwrap(), "mine");
    assert!(!mine.join("runout").exists());
    // A file.
    let (code, stderr) = dist(&mine.join("notes.txt"));
    assert_eq!(code, Some(1));
    assert!(stderr.contains("notes.txt is a file, not a folder"), "{stderr}");
}
