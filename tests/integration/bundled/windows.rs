//! The Windows build (`bash .ci/windows`: runout.exe, cross-compiled with
//! MinGW-w64), run here under Wine: it needs no DLL but Windows' own, names
//! GDAL 3.12 and PROJ 9.6, and gives the sample job's CSVs byte for byte as
//! this Linux build does, also from the folder `runout dist` writes.
//!
//! The exe is `RUNOUT_WINDOWS_EXE` (`.ci/test` and `.ci/windows --test`
//! set it), Wine's prefix `RUNOUT_WINEPREFIX` (made by `.ci/windows --test`
//! with the stand-in DLL that Debian 12's Wine lacks). Without them the
//! tests say so and pass, and under `CI=true` fail.

use super::{repo, same_csvs, BIN};
use crate::common::{s, skip};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Debian's wine64 lives in its package's own folder, not on PATH.
const WINE: &str = "/usr/lib/wine/wine64";

/// The DLLs a Windows 10 or later has of its own: runout.exe may import
/// these and nothing else.
const WINDOWS_DLLS: &[&str] = &[
    "advapi32.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "crypt32.dll",
    "gdi32.dll",
    "iphlpapi.dll",
    "kernel32.dll",
    "msvcrt.dll",
    "normaliz.dll",
    "ntdll.dll",
    "ole32.dll",
    "oleaut32.dll",
    "psapi.dll",
    "secur32.dll",
    "shell32.dll",
    "shlwapi.dll",
    "user32.dll",
    "userenv.dll",
    "wldap32.dll",
    "ws2_32.dll",
];

/// runout.exe and the Wine prefix, or None (a skip, said).
fn windows_exe() -> Option<(PathBuf, PathBuf)> {
    let exe = std::env::var_os("RUNOUT_WINDOWS_EXE").map(PathBuf::from);
    let prefix = std::env::var_os("RUNOUT_WINEPREFIX").map(PathBuf::from);
    match (exe, prefix) {
        (Some(exe), Some(prefix)) if exe.is_file() && prefix.is_dir() => Some((exe, prefix)),
        _ => {
            skip(
                "RUNOUT_WINDOWS_EXE or RUNOUT_WINEPREFIX is not set (or names nothing): run `bash .ci/windows --test`",
            );
            None
        }
    }
}

fn wine(prefix: &Path, exe: &Path, args: &[&str]) -> std::process::Output {
    Command::new(WINE)
        .arg(exe)
        .args(args)
        .env("WINEPREFIX", prefix)
        .env("WINEDEBUG", "-all")
        .env_remove("PROJ_DATA")
        .env_remove("PROJ_LIB")
        .env_remove("GDAL_DATA")
        .output()
        .expect("wine64 (Debian's wine64) runs")
}

#[test]
fn the_windows_exe_imports_only_windows_own_dlls() {
    let Some((exe, _)) = windows_exe() else { return };
    let o = Command::new("x86_64-w64-mingw32-objdump").arg("-p").arg(&exe).output().expect("MinGW-w64's objdump runs");
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let dlls: Vec<String> =
        text.lines().filter_map(|l| l.trim().strip_prefix("DLL Name: ")).map(|d| d.to_ascii_lowercase()).collect();
    assert!(dlls.contains(&"kernel32.dll".to_string()), "{dlls:?}");
    let foreign: Vec<&String> = dlls.iter().filter(|d| !WINDOWS_DLLS.contains(&d.as_str())).collect();
    assert!(foreign.is_empty(), "runout.exe needs DLLs that Windows does not have: {foreign:?}");
}

#[test]
fn the_windows_exe_runs_the_sample_under_wine_as_the_linux_build_does() {
    let Some((exe, prefix)) = windows_exe() else { return };
    let v = wine(&prefix, &exe, &["--version"]);
    let version = String::from_utf8_lossy(&v.stdout);
    assert!(version.contains("GDAL 3.12.") && version.contains("PROJ 9.6.") && version.contains("bundled"), "{v:?}");

    let tmp = tempfile::tempdir().unwrap();
    let job = repo().join("samples/avakot/runout.toml");
    let linux = tmp.path().join("linux");
    let o = Command::new(BIN).args(["run", s(&job), "--out", s(&linux), "--progress", "off"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));

    let windows = tmp.path().join("windows");
    let o = wine(&prefix, &exe, &["run", s(&job), "--out", s(&windows), "--progress", "off"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("proj.db") && !stderr.contains("Warning") && !stderr.contains("ERROR"), "{stderr}");
    assert!(same_csvs(&windows, &linux) >= 4);

    // The folder a user is handed: runout.exe and share\, run from there.
    let dist = tmp.path().join("runout-windows-x86_64");
    let o = wine(&prefix, &exe, &["dist", "--out", s(&dist)]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dist.join("runout.exe").is_file() && dist.join("share/proj/proj.db").is_file());
    let from_dist = tmp.path().join("from-dist");
    let o = wine(&prefix, &dist.join("runout.exe"), &["run", s(&job), "--out", s(&from_dist), "--progress", "off"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("Warning") && !stderr.contains("ERROR"), "{stderr}");
    assert!(same_csvs(&from_dist, &linux) >= 4);
}

/// `runout.exe qgis-plugin --with-binary` packs runout.exe itself, where
/// the plugin looks for it on 64-bit Windows (binary.py's platform name),
/// with its data.
#[test]
fn the_windows_exe_packs_itself_into_the_plugins_zip() {
    let Some((exe, prefix)) = windows_exe() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let o = wine(&prefix, &exe, &["qgis-plugin", "--with-binary", "--out", s(tmp.path())]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let zip = tmp.path().join("runout_processing-windows-x86_64.zip");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&zip).unwrap()).unwrap();
    let mut packed = Vec::new();
    std::io::Read::read_to_end(
        &mut archive.by_name("runout_processing/bin/windows-x86_64/runout.exe").unwrap(),
        &mut packed,
    )
    .unwrap();
    assert!(packed == std::fs::read(&exe).unwrap(), "the packed exe is not the one that ran");
    assert!(archive.by_name("runout_processing/bin/windows-x86_64/share/proj/proj.db").is_ok());
    assert!(archive.by_name("runout_processing/binary.py").is_ok());
}

/// The Windows wheel `.ci/windows` left in RUNOUT_WHEELS (or
/// target/wheels/), or None (a skip, said).
fn windows_wheel() -> Option<PathBuf> {
    let folder = std::env::var_os("RUNOUT_WHEELS").map(PathBuf::from).unwrap_or_else(|| repo().join("target/wheels"));
    let name = format!("runout-{}-py3-none-win_amd64.whl", env!("CARGO_PKG_VERSION"));
    let path = folder.join(&name);
    if !path.is_file() {
        skip(&format!("no {name} in {}: run `bash .ci/windows` (or set RUNOUT_WHEELS)", folder.display()));
        return None;
    }
    Some(path)
}

/// pip, as on Windows (`--platform win_amd64`), installs the Windows wheel:
/// runout.exe among the scripts and GDAL's and PROJ's data in
/// share\runout\ beside them, where that runout.exe finds it; run from
/// there under Wine it gives the sample's CSVs as this Linux build does.
#[test]
fn the_windows_wheel_installs_with_pip_and_runs_the_sample() {
    let Some((_, prefix)) = windows_exe() else { return };
    let Some(wheel) = windows_wheel() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("site");
    let o = Command::new("/usr/bin/python3")
        .args(["-m", "pip", "install", "--no-index", "--no-deps", "--disable-pip-version-check", "--no-cache-dir"])
        .args(["--platform", "win_amd64", "--only-binary=:all:", "--target"])
        .arg(&target)
        .arg(&wheel)
        .env("PIP_CONFIG_FILE", "/dev/null")
        .output()
        .unwrap();
    assert!(o.status.success(), "pip install {}: {}", wheel.display(), String::from_utf8_lossy(&o.stderr));
    let exe = target.join("bin/runout.exe");
    assert!(exe.is_file(), "no bin/runout.exe in {}", target.display());
    assert!(target.join("share/runout/proj/proj.db").is_file(), "no share/runout/proj/proj.db");
    // The environment's data only: nothing from the build folder.
    let out = tmp.path().join("out");
    let job = repo().join("samples/avakot/runout.toml");
    let o = wine(&prefix, &exe, &["run", s(&job), "--out", s(&out), "--progress", "off"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("Warning") && !stderr.contains("ERROR"), "{stderr}");
    let linux = tmp.path().join("linux");
    let o = Command::new(BIN).args(["run", s(&job), "--out", s(&linux), "--progress", "off"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(same_csvs(&out, &linux) >= 4);
}
