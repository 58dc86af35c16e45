//! What Windows changes, run on Windows (CI: under Wine, by `bash
//! .ci/windows --test`): folders with spaces, accents and more than 260
//! characters, drive-letter paths with backslashes in a job file with CRLF
//! line ends, an output folder that another program holds, the lock, and
//! the cancel that the QGIS plugin sends there (standard input closed:
//! Windows has no SIGTERM). Elsewhere this file compiles to nothing; the
//! same behaviours' Unix tests are in tests/integration/catalogue/.
#![cfg(windows)]

use crate::common::*;
use std::os::windows::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_runout");

fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples").join("avakot")
}

/// A path as a Windows user types it: drive letter and backslashes, not
/// the `\\?\` form that std's canonicalize gives.
fn windows_path(p: &Path) -> String {
    let plain = dunce::canonicalize(p).unwrap().display().to_string();
    assert!(plain.as_bytes().get(1) == Some(&b':') && plain.contains('\\'), "{plain}");
    plain
}

fn copy_sample(to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(sample()).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

fn runout(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).env("CI", "1").output().expect("runout.exe runs")
}

/// The sample job run into `out` (exit 0); the files it wrote.
fn sample_run(out: &Path) -> Vec<(String, Vec<u8>)> {
    let job = sample().join("runout.toml");
    let o = runout(&["run", s(&job), "--out", s(out), "--progress", "off"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    files_in(out, &[])
}

/// The CSV files of a run folder, by name.
fn csvs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files_in(dir, &[]).into_iter().filter(|(n, _)| n.ends_with(".csv")).collect()
}

/// The sample job, its file rewritten with CRLF line ends and its inputs
/// named by absolute drive-letter paths with backslashes (TOML's literal
/// strings, as a user writes them), in a folder whose name has spaces and
/// accents, nested until the output folder's path is longer than 260
/// characters (Windows' old MAX_PATH): the same CSVs as the sample run
/// from the repository with forward slashes.
#[test]
fn a_job_with_windows_paths_crlf_and_a_long_folder_runs_as_the_sample_does() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    let job = sample().join("runout.toml");
    sample_run(&reference);

    let mut deep = tmp.path().join("Lawinenbahnen Übersicht – été 2026");
    while deep.display().to_string().len() < 250 {
        deep = deep.join("Zone à risque élevé");
    }
    copy_sample(&deep);
    let folder = windows_path(&deep);
    let text = std::fs::read_to_string(&job).unwrap();
    let mut rewritten = String::new();
    for line in text.lines() {
        let line = match line.split_once(" = \"") {
            Some((key, value)) if ["dem", "paths", "split_points"].contains(&key) => {
                format!("{key} = '{folder}\\{}", value.trim_end_matches('"')) + "'"
            }
            _ => line.to_string(),
        };
        rewritten.push_str(&line);
        rewritten.push_str("\r\n");
    }
    assert!(rewritten.contains(":\\") && rewritten.contains("\r\n"), "{rewritten}");
    std::fs::write(deep.join("runout.toml"), &rewritten).unwrap();
    let out = format!("{folder}\\Ergebnis (Lauf 1)");
    assert!(out.len() > 260, "{} characters", out.len());
    let o = runout(&["run", &format!("{folder}\\runout.toml"), "--out", &out, "--progress", "off"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(csvs(Path::new(&out)), csvs(&reference));
    let manifest = std::fs::read_to_string(Path::new(&out).join("runout-run.json")).unwrap();
    assert!(manifest.contains("Übersicht – été"), "the manifest names the folder as given");
}

/// A handle on the output folder that does not share deletion (a command
/// prompt whose current folder it is holds one such): the finished run
/// cannot be swapped in; runout says which program to close, the previous
/// run stays whole, nothing is left beside it; once the handle is closed
/// the same run goes through.
#[test]
fn a_folder_another_program_holds_keeps_the_previous_run_and_says_what_to_close() {
    const FILE_SHARE_READ: u32 = 0x1;
    const FILE_SHARE_WRITE: u32 = 0x2;
    const FILE_FLAG_BACKUP_SEMANTICS: u32 = 0x0200_0000;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let job = sample().join("runout.toml");
    let before = sample_run(&out);

    let held = std::fs::OpenOptions::new()
        .read(true)
        .share_mode(FILE_SHARE_READ | FILE_SHARE_WRITE)
        .custom_flags(FILE_FLAG_BACKUP_SEMANTICS)
        .open(&out)
        .unwrap();
    let o = runout(&["run", s(&job), "--out", s(&out), "--progress", "off"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot move the previous run") && stderr.contains("a program has a file of it open"),
        "{stderr}"
    );
    assert!(stderr.contains("close the project or the layers there and run again"), "{stderr}");
    assert_eq!(files_in(&out, &[]), before, "the previous run whole");
    let beside: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "out")
        .collect();
    assert_eq!(beside, Vec::<String>::new(), "left beside --out");

    drop(held);
    let o = runout(&["run", s(&job), "--out", s(&out), "--progress", "off"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Another run's lock (Windows' LockFileEx, as std's File::try_lock takes
/// it) keeps a run out, naming the process the lock file names.
#[test]
fn a_held_lock_names_the_run_that_holds_it() {
    use std::io::Write;
    let tmp = tempfile::tempdir().unwrap();
    let mut lock = std::fs::File::create(tmp.path().join(".out.runout-lock")).unwrap();
    lock.try_lock().unwrap();
    write!(lock, "4242").unwrap();
    let job = sample().join("runout.toml");
    let o = runout(&["run", s(&job), "--out", s(&tmp.path().join("out")), "--progress", "off"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("another runout run (process 4242) is writing to"), "{stderr}");
    assert!(!tmp.path().join("out").exists());
}

/// The QGIS plugin's Cancel on Windows: runout's standard input closed
/// mid-run (`--cancel-on-stdin-close`) ends it within seconds, exit 1, the
/// partial folder removed, the previous run whole.
#[test]
fn closing_stdin_cancels_a_run_on_windows() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let before = sample_run(&out);

    let dem = tmp.path().join("dem.tif");
    // 30 degrees for 1 km, then flat: each path's beta point at 1 km.
    let t30 = 30f64.to_radians().tan();
    write_dem(&dem, &DemSpec { rows: 200, ..DemSpec::default() }, |u, _| 2000.0 - t30 * u.min(1000.0));
    let feats: Vec<LineFeature> = (0..20_000)
        .map(|i| {
            let v = 10.0 + 0.04 * i as f64;
            line(&format!("p{i}"), &[(20.0, v), (1300.0, v)])
        })
        .collect();
    write_lines(&tmp.path().join("many.gpkg"), Some(EPSG), &feats);
    let stderr_file = tmp.path().join("stderr.txt");
    let mut child = Command::new(BIN)
        .args(["run", "--dem", s(&dem), "--paths", s(&tmp.path().join("many.gpkg")), "--out", s(&out)])
        .args(["--progress", "json", "--cancel-on-stdin-close"])
        .env("CI", "1")
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&stderr_file).unwrap())
        .spawn()
        .unwrap();
    let progressed = || std::fs::read_to_string(&stderr_file).unwrap_or_default().contains(r#""event":"progress""#);
    let started = std::time::Instant::now();
    while !progressed() && started.elapsed().as_secs() < 300 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before its standard input closed");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(progressed(), "no progress in 5 minutes");
    let closed = std::time::Instant::now();
    drop(child.stdin.take());
    let status = child.wait().unwrap();
    let took = closed.elapsed().as_secs_f64();
    let stderr = std::fs::read_to_string(&stderr_file).unwrap();
    let last: Vec<&str> = stderr.lines().rev().take(2).collect();
    assert_eq!(status.code(), Some(1), "{last:?}");
    assert!(took < 10.0, "the run ended {took:.1} s after its standard input closed");
    assert_eq!(last[0], r#"{"event":"end","exit_code":1}"#, "{last:?}");
    assert!(last[1].contains("interrupted: the partial output was removed"), "{last:?}");
    assert_eq!(files_in(&out, &[]), before, "the previous run whole");
    let started = std::time::Instant::now();
    let stray = || -> Vec<String> {
        std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".runout-") && !n.ends_with(".runout-lock"))
            .collect()
    };
    while !stray().is_empty() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(stray(), Vec::<String>::new(), "left beside --out");
}
