//! The third round of hostile inputs: ranges no avalanche has, small input
//! files that are not small (or not files), values of the wrong kind, and
//! what a run leaves out without being asked. Each case asserts its exit
//! code, its message's words, and, where fatal, the previous run whole.

use super::*;

/// A fit.json of this Gumbel range and bootstrap resamples (u, b), its
/// regression unusable (a Gumbel run needs none).
fn fit_json(u: &str, b: &str, resampled: &[(&str, &str)]) -> String {
    let interval = r#"{ "low": 0.1, "high": 0.2 }"#;
    let bootstrap = if resampled.is_empty() {
        String::new()
    } else {
        let fits: Vec<String> = resampled.iter().map(|(u, b)| format!(r#"{{ "u": {u}, "b": {b} }}"#)).collect();
        format!(
            r#""gumbel_bootstrap": {{ "resamples": {n}, "seed": 1, "fitted": {n}, "u": {interval}, "b": {interval}, "x_p": [], "resampled": [{}] }},"#,
            fits.join(", "),
            n = resampled.len()
        )
    };
    format!(
        r#"{{ "gumbel": {{ "u": {u}, "b": {b}, "n": 30, "r": 0.98, "method": "least squares" }}, {bootstrap}
  "regression": {{ "k1": null, "k2": null, "k3": null, "k4": null, "sd": null, "r": null, "n": 30, "with_zpp": false, "unusable": "every path has the same beta" }},
  "inputs": {{}} }}"#
    )
}

/// Runs each case into `out` over a good run: exit 1, every word in the
/// message, the previous run whole, nothing left beside it.
fn refused(f: &Fixture, cases: &[(Vec<String>, Vec<&str>)]) {
    checked(f, cases, false)
}

/// As `refused`, for ranges whose fault may be each path's own (a region's
/// range file): exit 1 with the words, or exit 2 with them in paths.csv.
fn refused_or_each_path(f: &Fixture, cases: &[(Vec<String>, Vec<&str>)]) {
    checked(f, cases, true)
}

fn checked(f: &Fixture, cases: &[(Vec<String>, Vec<&str>)], or_each_path: bool) {
    let good = f.run_in("out", &f.base());
    assert_eq!(good.code, 0, "{}", good.stderr);
    let before = snapshot(&f.p("out"));
    for (args, words) in cases {
        let r = f.run_in("out", args);
        assert!(r.code == 1 || or_each_path && r.code == 2, "{args:?}: exit 1\n{}", r.stderr);
        for w in words {
            assert!(r.stderr.contains(w), "{args:?}: exit {}, stderr lacks '{w}':\n{}", r.code, r.stderr);
        }
        for raw in ["panicked", "hGeom", "Invalid coordinate", "CPL error class"] {
            assert!(!r.stderr.contains(raw), "{args:?}: {raw}: {}", r.stderr);
        }
        assert!(!r.stderr.contains(&"0".repeat(20)), "{args:?}: a number of hundreds of digits: {}", r.stderr);
        if r.code == 1 {
            assert_eq!(snapshot(&f.p("out")), before, "{args:?}: the previous run is not whole");
        }
    }
    no_leftovers(f.dir.path());
}

#[test]
fn a_gumbel_range_no_avalanche_has_is_refused_however_it_arrives() {
    let f = Fixture::new();
    let write = |name: &str, text: String| {
        std::fs::write(f.p(name), text).unwrap();
        f.s(name)
    };
    let negative = write("negative_u.json", fit_json("-0.5", "0.07", &[]));
    let huge_b = write("huge_b.json", fit_json("0.14", "1e300", &[]));
    let ok = [("0.14", "0.08"); 60];
    let mut bad_resample = ok.to_vec();
    bad_resample[17] = ("-3.5", "0.08");
    let bad_resample = write("bad_resample.json", fit_json("0.14", "0.08", &bad_resample));
    let mut vast_resample = ok.to_vec();
    vast_resample[3] = ("0.14", "1e308");
    let vast_resample = write("vast_resample.json", fit_json("0.14", "0.08", &vast_resample));
    let digits = format!("1{}", "0".repeat(300));
    let mut long_resample = ok.to_vec();
    long_resample[0] = (&digits, "0.08");
    let long_resample = write("long_resample.json", fit_json("0.14", "0.08", &long_resample));
    let job =
        write("job.toml", format!("dem = '{}'\npaths = '{}'\nu = -0.5\nb = 0.07\n", f.s("dem.tif"), f.s("paths.gpkg")));
    let span = "lies outside the span -0.1 to 1";
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        // The paper's regions have u 0.08 to 0.37: -0.5 places the run-outs
        // hundreds of metres above the beta point.
        (with(&f.base(), &["--u=-0.5", "--b", "0.07"]), vec!["u = -0.5, b = 0.07", "u = -0.5 ", span]),
        (vec![job], vec!["u = -0.5 ", span]),
        (with(&f.base(), &["--u", "0.14", "--b", "0.9"]), vec!["b = 0.9 lies outside the span 0 to 0.5"]),
        (with(&f.base(), &["--fit", &negative]), vec!["u = -0.5 ", span]),
        (with(&f.base(), &["--fit", &huge_b]), vec!["b = 1e300 lies outside the span 0 to 0.5"]),
        // The bootstrap's fits make the band: each is checked, named by its place.
        (with(&f.base(), &["--fit", &bad_resample]), vec!["the bootstrap's fit 18 of 60", "u = -3.5 ", span]),
        (with(&f.base(), &["--fit", &vast_resample]), vec!["the bootstrap's fit 4 of 60", "b = 1e308"]),
        (with(&f.base(), &["--fit", &long_resample]), vec!["the bootstrap's fit 1 of 60", "u = 1e300"]),
    ];
    refused(&f, &cases);
}

#[cfg(unix)]
#[test]
fn a_small_input_is_read_only_from_a_file_and_only_so_large() {
    let f = Fixture::new();
    // Ten million resamples: far past the 32 MiB a fit.json may hold; the
    // run refuses it before reading it whole.
    let big = f.p("big.json");
    {
        use std::io::Write;
        let mut w = std::io::BufWriter::new(std::fs::File::create(&big).unwrap());
        write!(w, r#"{{ "gumbel": {{ "u": 0.14, "b": 0.08, "n": 30, "r": 0.98, "method": "x" }}, "gumbel_bootstrap": {{ "resampled": ["#).unwrap();
        for k in 0..1_000_000 {
            write!(w, r#"{}{{ "u": 0.14000000000001, "b": 0.08000000000001 }}"#, if k == 0 { "" } else { "," })
                .unwrap();
        }
        write!(w, "]}}}}").unwrap();
    }
    assert!(std::fs::metadata(&big).unwrap().len() > 32 << 20);
    let fifo = f.p("fifo.json");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success(), "mkfifo");
    let fifo_job = f.p("fifo.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo_job).status().unwrap().success(), "mkfifo");
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            with(&f.base(), &["--fit", s(&big)]),
            vec!["fit file ", "big.json: is larger than the 32 MiB such a file may hold"],
        ),
        (with(&f.base(), &["--fit", "/dev/zero"]), vec!["fit file /dev/zero: is a device, not a file"]),
        // A FIFO would block the run for ever: refused before it is opened.
        (with(&f.base(), &["--fit", s(&fifo)]), vec!["fifo.json: is a FIFO, not a file"]),
        (vec![s(&fifo_job).to_string()], vec!["job file ", "fifo.toml: is a FIFO, not a file"]),
        (vec!["/dev/zero".to_string()], vec!["job file /dev/zero: is a device, not a file"]),
    ];
    refused(&f, &cases);
}

#[test]
fn a_yes_or_no_attribute_is_no_number() {
    let f = Fixture::new();
    let down = [(20.0, 50.0), (2300.0, 50.0)];
    let layer = f.geojson(
        "paths.geojson",
        &[
            feature("yes", &down, r#""beta_x_m": true"#),
            feature("plain", &[(20.0, 80.0), (2300.0, 80.0)], r#""beta_x_m": null"#),
        ],
    );
    let r = f.run_in("out", &["--dem".into(), f.s("dem.tif"), "--paths".into(), layer]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let paths = read_csv(&f.p("out/paths.csv"));
    let status = |id: &str| paths.iter().find(|p| p["path_id"] == id).unwrap()["status"].clone();
    assert!(status("yes").contains("beta_x_m = true is yes or no, not a number"), "{}", status("yes"));
    assert_eq!(status("plain"), "ok");
}

#[test]
fn a_project_left_out_by_the_vector_formats_is_said() {
    let f = Fixture::new();
    let r = f.run_in("out", &with(&f.base(), &["--vector-format", "geojson"]));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!f.p("out/runout.qgs").exists());
    assert!(
        r.stderr.contains("warning: no QGIS project (runout.qgs) is written: it reads runout.gpkg"),
        "{}",
        r.stderr
    );
    // Said where it was asked for neither way; not where it was refused.
    let r = f.run_in("out2", &with(&f.base(), &["--vector-format", "geojson", "--project", "false"]));
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("runout.qgs"), "{}", r.stderr);
}

/// The fixture's terrain as an ESRI ASCII grid written by hand (500 x 200
/// cells of 5 m, its corner where the GeoTIFF's is), with `edit` applied
/// to its text.
fn ascii_grid(f: &Fixture, name: &str, edit: impl Fn(String) -> String) -> String {
    use std::fmt::Write;
    let (cols, rows, cell) = (500, 200, 5.0);
    let mut text = format!(
        "ncols {cols}\nnrows {rows}\nxllcorner {X0}\nyllcorner {}\ncellsize {cell}\nNODATA_value -9999\n",
        Y0 - rows as f64 * cell
    );
    for _ in 0..rows {
        let row: Vec<String> =
            (0..cols).map(|c| format!("{:.3}", 2000.0 - T30 * ((c as f64 + 0.5) * cell).min(1000.0))).collect();
        let _ = writeln!(text, "{}", row.join(" "));
    }
    std::fs::write(f.p(name), edit(text)).unwrap();
    f.s(name)
}

#[test]
fn a_text_grid_is_read_as_written_or_refused() {
    let f = Fixture::new();
    let crs = format!("EPSG:{EPSG}");
    let grid = |name: &str, edit: &dyn Fn(String) -> String| {
        vec![
            "--dem".into(),
            ascii_grid(&f, name, edit),
            "--dem-crs".into(),
            crs.clone(),
            "--paths".into(),
            f.s("paths.gpkg"),
        ]
    };
    // The grid as written runs as the GeoTIFF does.
    let good = f.run_in("asc", &grid("good.asc", &|t| t));
    assert_eq!(good.code, 0, "{}", good.stderr);
    let (a, b) = (read_csv(&f.p("asc/runout.csv")), read_csv(&f.run_in("tif", &f.base()).out.join("runout.csv")));
    assert_eq!(
        a.iter().map(|r| &r["x_runout_m"]).collect::<Vec<_>>(),
        b.iter().map(|r| &r["x_runout_m"]).collect::<Vec<_>>()
    );
    let cell_of = |t: String, row: usize, col: usize, to: &str| -> String {
        let mut lines: Vec<String> = t.lines().map(String::from).collect();
        let mut cells: Vec<String> = lines[6 + row - 1].split(' ').map(String::from).collect();
        cells[col - 1] = to.into();
        lines[6 + row - 1] = cells.join(" ");
        lines.join("\n") + "\n"
    };
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (grid("zero.asc", &|t| t.replace("cellsize 5\n", "cellsize 0\n")), vec!["zero.asc: has cells 0 m wide", "cellsize"]),
        (grid("negative.asc", &|t| t.replace("cellsize 5\n", "cellsize -5\n")), vec!["negative.asc: has cells -5 m wide"]),
        // GDAL would read 1234.5 and 0 here, in silence.
        (
            grid("letters.asc", &|t| cell_of(t, 12, 40, "1234.5abc")),
            vec!["letters.asc: is an ESRI ASCII grid, and the cell of row 12, column 40 reads '1234.5abc', which is no number: mend the file"],
        ),
        (grid("word.asc", &|t| cell_of(t, 3, 7, "abc")), vec!["the cell of row 3, column 7 reads 'abc', which is no number"]),
        (
            grid("short.asc", &|t| t[..t.len() - 30].to_string()),
            vec!["short.asc: is an ESRI ASCII grid, and it holds ", "cells where its header gives 500 x 200 = 100000"],
        ),
    ];
    refused(&f, &cases);
}

/// A text grid is copied into a tiled GeoTIFF in the temporary folder;
/// where that folder is full, the run stops (exit 1) saying so, and the
/// previous run stays whole.
#[cfg(unix)]
#[test]
fn a_full_temporary_folder_stops_a_text_grids_copy() {
    if !as_root("the full temporary folder test (it mounts a small tmpfs)") {
        return;
    }
    let mut f = Fixture::new();
    let tmp = f.p("tmp");
    let _guard = super::Tmpfs::mount(&tmp, "300k");
    let dem = ascii_grid(&f, "dem.asc", |t| t);
    let args =
        vec!["--dem".into(), dem, "--dem-crs".into(), format!("EPSG:{EPSG}"), "--paths".into(), f.s("paths.gpkg")];
    // The copy needs about 1 MB: 2 tiles of 256 x 256 cells of 8 bytes.
    let tmp_dir: &'static str = Box::leak(s(&tmp).to_string().into_boxed_str());
    f.env.push(("TMPDIR", tmp_dir));
    refused(&f, &[(args, vec!["dem.asc: could not be copied into a tiled GeoTIFF in ", "the disk is full", "TMPDIR"])]);
    assert_eq!(std::fs::read_dir(&tmp).unwrap().count(), 0, "the copy's folder removed");
}

/// A DEM whose cells fail part-way through the run (here a file cut short:
/// its header and first rows whole, the rows under a path gone) cannot
/// serve it: exit 1 with GDAL's reason in words, not every path's error.
#[test]
fn a_dem_that_fails_part_way_is_fatal_and_keeps_the_previous_run() {
    let f = Fixture::new();
    // One path over the DEM's first rows, one over its last (600 to 900 m
    // south of its top edge, rows 120 to 180 of 200).
    write_lines(
        &f.p("two.gpkg"),
        Some(EPSG),
        &[line("top", &[(20.0, 50.0), (2300.0, 50.0)]), line("bottom", &[(20.0, 850.0), (2300.0, 850.0)])],
    );
    let args = |dem: &str| vec!["--dem".to_string(), f.s(dem), "--paths".into(), f.s("two.gpkg")];
    let good = f.run_in("out", &args("dem.tif"));
    assert_eq!(good.code, 0, "{}", good.stderr);
    let before = snapshot(&f.p("out"));
    let bytes = std::fs::read(f.p("dem.tif")).unwrap();
    std::fs::write(f.p("cut.tif"), &bytes[..bytes.len() * 55 / 100]).unwrap();
    let r = f.run_in("out", &args("cut.tif"));
    assert_eq!(r.code, 1, "{}", r.stderr);
    for w in ["error: DEM ", "cut.tif: failed part-way through the run, on path ", "could not be read", "check it"] {
        assert!(r.stderr.contains(w), "lacks {w:?}: {}", r.stderr);
    }
    assert!(
        !r.stderr.contains("CPL error class") && !r.stderr.contains("no reason given"),
        "GDAL's reason in words: {}",
        r.stderr
    );
    assert_eq!(snapshot(&f.p("out")), before, "the previous run whole");
    no_leftovers(f.dir.path());
}

/// `runout qgis-plugin --out`: the zip written aside and moved into place,
/// so that a link named like it is replaced, never written through, and an
/// `--out` that is a file is said in words.
#[cfg(unix)]
#[test]
fn the_plugins_zip_is_never_written_through_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let plugin = |out: &Path| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
            .args(["qgis-plugin", "--local", "--out"])
            .arg(out)
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let theirs = dir.path().join("theirs.txt");
    std::fs::write(&theirs, "the user's own file").unwrap();
    let zip = dir.path().join("runout_processing.zip");
    std::os::unix::fs::symlink(&theirs, &zip).unwrap();
    let (code, stderr) = plugin(dir.path());
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(std::fs::read_to_string(&theirs).unwrap(), "the user's own file", "the link's target untouched");
    let zip_meta = std::fs::symlink_metadata(&zip).unwrap();
    assert!(zip_meta.is_file() && zip_meta.len() > 1000, "the link replaced by the zip");
    assert_eq!(&std::fs::read(&zip).unwrap()[..2], b"PK");
    // Nothing left beside it.
    let names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.contains("runout-new")), "{names:?}");
    // --out a file.
    let (code, stderr) = plugin(&theirs);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("--out ") && stderr.contains("theirs.txt is a file, not a folder"), "{stderr}");
    assert!(!stderr.contains("os error"), "{stderr}");
}

/// A good run in `out` and its files, and many.gpkg: 20 000 paths of
/// 1.3 km side by side, 4 cm apart, for a run long enough to be cancelled.
fn a_good_run_and_many_paths() -> (Fixture, Vec<(String, Vec<u8>)>) {
    let f = Fixture::new();
    let first = f.run_in("out", &f.base());
    assert_eq!(first.code, 0, "{}", first.stderr);
    let before = snapshot(&f.p("out"));
    let feats: Vec<LineFeature> = (0..20_000)
        .map(|i| {
            let v = 10.0 + 0.04 * i as f64;
            line(&format!("p{i}"), &[(20.0, v), (1300.0, v)])
        })
        .collect();
    write_lines(&f.p("many.gpkg"), Some(EPSG), &feats);
    (f, before)
}

/// SIGTERM (the QGIS plugin's Cancel) ends a run of many paths within a
/// few seconds wherever it is, with the previous run whole; the partial
/// output, gigabytes on a regional run, is gone soon after.
#[cfg(unix)]
#[test]
fn sigterm_ends_a_run_of_many_paths_within_seconds() {
    let (f, before) = a_good_run_and_many_paths();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["run", "--dem", &f.s("dem.tif"), "--paths", &f.s("many.gpkg"), "--out", &f.s("out")])
        .env("CI", "1")
        .stdout(std::process::Stdio::null())
        // To a file: a pipe nobody reads would stop the run at its 64 KiB.
        .stderr(std::fs::File::create(f.p("stderr.txt")).unwrap())
        .spawn()
        .unwrap();
    // Signalled once the run has written a good part of its output.
    let staging = f.p(&format!(".out.runout-new-{}", child.id()));
    let size = || {
        std::fs::read_dir(&staging)
            .map_or(0, |d| d.flatten().filter_map(|e| e.metadata().ok()).map(|m| m.len()).sum::<u64>())
    };
    let started = std::time::Instant::now();
    while size() < 100 << 20 && started.elapsed().as_secs() < 120 {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before it was signalled");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(size() >= 100 << 20, "the run wrote less than 100 MB in 2 minutes");
    let signalled = std::time::Instant::now();
    // SAFETY: sending a signal to our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let status = child.wait().unwrap();
    let took = signalled.elapsed().as_secs_f64();
    let stderr = std::fs::read_to_string(f.p("stderr.txt")).unwrap();
    let stderr: Vec<&str> = stderr.lines().rev().take(3).collect();
    assert_eq!(status.code(), Some(1), "{stderr:?}");
    assert!(took < 5.0, "the run ended {took:.1} s after SIGTERM");
    assert!(stderr[0].contains("interrupted: the partial output was removed"), "{stderr:?}");
    assert_eq!(snapshot(&f.p("out")), before, "the previous run whole");
    super::no_leftovers_within(f.dir.path(), 60);
}

/// `--cancel-on-stdin-close` (the QGIS plugin's Cancel, which on Windows
/// has no signal to send): standard input closing mid-run ends it as
/// SIGTERM does, within seconds, the partial output removed and the
/// previous run whole; while standard input stays open the run goes on.
#[test]
fn closing_stdin_cancels_a_run_that_asked_for_it() {
    use std::io::Write;
    let (f, before) = a_good_run_and_many_paths();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["run", "--dem", &f.s("dem.tif"), "--paths", &f.s("many.gpkg"), "--out", &f.s("out")])
        .args(["--progress", "json", "--cancel-on-stdin-close"])
        .env("CI", "1")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .stderr(std::fs::File::create(f.p("stderr.txt")).unwrap())
        .spawn()
        .unwrap();
    // Bytes written to its standard input are read and ignored.
    child.stdin.as_mut().unwrap().write_all(b"anything\n").unwrap();
    let progressed = || std::fs::read_to_string(f.p("stderr.txt")).unwrap().contains(r#""event":"progress""#);
    let started = std::time::Instant::now();
    while !progressed() && started.elapsed().as_secs() < 120 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before its standard input closed");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert!(progressed(), "no progress in 2 minutes");
    let closed = std::time::Instant::now();
    drop(child.stdin.take());
    let status = child.wait().unwrap();
    let took = closed.elapsed().as_secs_f64();
    let stderr = std::fs::read_to_string(f.p("stderr.txt")).unwrap();
    let last: Vec<&str> = stderr.lines().rev().take(2).collect();
    assert_eq!(status.code(), Some(1), "{last:?}");
    assert!(took < 5.0, "the run ended {took:.1} s after its standard input closed");
    assert_eq!(last[0], r#"{"event":"end","exit_code":1}"#, "{last:?}");
    assert!(last[1].contains("interrupted: the partial output was removed"), "{last:?}");
    assert_eq!(snapshot(&f.p("out")), before, "the previous run whole");
    super::no_leftovers_within(f.dir.path(), 60);
}

/// `runout atlas` on a project whose layers lie on a server that accepts
/// and never answers: stopped after `--timeout`, in words; on SIGTERM it
/// ends at once with QGIS's process, and leaves nothing in the temporary
/// folder (QGIS's settings folder and its own temporary files).
#[cfg(unix)]
#[test]
fn an_atlas_that_cannot_load_its_layers_stops_and_leaves_nothing() {
    if !qgis_present() {
        return;
    }
    let f = Fixture::new();
    let good = f.run_in("out", &with(&f.base(), &["--p", "0.5"]));
    assert_eq!(good.code, 0, "{}", good.stderr);
    // A server that accepts every connection and never says a word.
    let server = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = server.local_addr().unwrap().port();
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for c in server.incoming() {
            held.push(c);
        }
    });
    // The run's project with its layers on that server (a copy of the
    // run beside it: the run itself stays whole).
    let remote = f.p("remote");
    std::fs::create_dir(&remote).unwrap();
    for e in std::fs::read_dir(f.p("out")).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), remote.join(e.file_name())).unwrap();
        }
    }
    let qgs = std::fs::read_to_string(remote.join("runout.qgs")).unwrap();
    let moved = qgs.replace("./runout.gpkg", &format!("/vsicurl/http://127.0.0.1:{port}/runout.gpkg"));
    assert_ne!(moved, qgs);
    std::fs::write(remote.join("runout.qgs"), moved).unwrap();
    let tmp = f.p("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let atlas = |timeout: &str| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_runout"));
        cmd.args(["atlas", &f.s("remote"), "--pdf", &f.s("atlas.pdf"), "--timeout", timeout])
            .env("TMPDIR", &tmp)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped());
        cmd
    };
    let left = || std::fs::read_dir(&tmp).unwrap().map(|e| e.unwrap().file_name()).collect::<Vec<_>>();
    let started = std::time::Instant::now();
    let o = atlas("12").output().unwrap();
    let took = started.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("had not exported the atlas of ") && stderr.contains("after 12 s and was stopped"),
        "{stderr}"
    );
    assert!(took < 30.0, "stopped {took:.0} s after it started");
    assert!(!f.p("atlas.pdf").exists());
    assert_eq!(left(), Vec::<std::ffi::OsString>::new(), "left in the temporary folder");
    // SIGTERM while QGIS waits on the server.
    let mut child = atlas("600").spawn().unwrap();
    std::thread::sleep(std::time::Duration::from_secs(4));
    let signalled = std::time::Instant::now();
    // SAFETY: a signal to our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(1));
    assert!(signalled.elapsed().as_secs_f64() < 5.0, "ended {:.1} s after SIGTERM", signalled.elapsed().as_secs_f64());
    // QGIS's process ended with it: nothing writes in the folder any more.
    std::thread::sleep(std::time::Duration::from_secs(1));
    assert_eq!(left(), Vec::<std::ffi::OsString>::new(), "left in the temporary folder after SIGTERM");
    assert!(!f.p("atlas.pdf").exists());
}

/// A ranges layer of one region (GeoJSON in the fixture's CRS) whose
/// polygon's geometry is `geometry` (its JSON) and range `range`.
fn region(f: &Fixture, name: &str, geometry: &str, range: &str) -> String {
    let text = format!(
        r#"{{"type":"FeatureCollection","crs":{{"type":"name","properties":{{"name":"urn:ogc:def:crs:EPSG::32632"}}}},"features":[{{"type":"Feature","properties":{{"id":"r1","range":"{range}"}},"geometry":{geometry}}}]}}"#
    );
    std::fs::write(f.p(name), text).unwrap();
    f.s(name)
}

/// A polygon's JSON geometry of these map coordinates, closed.
fn polygon_json(pts: &[(f64, f64)]) -> String {
    let mut ring: Vec<String> = pts.iter().map(|(x, y)| format!("[{x},{y}]")).collect();
    ring.push(ring[0].clone());
    format!(r#"{{"type":"Polygon","coordinates":[[{}]]}}"#, ring.join(","))
}

#[test]
fn a_ranges_layer_is_checked_as_a_paths_layer_is() {
    let f = Fixture::new();
    let (x0, y0) = map(0.0, 0.0);
    let square = polygon_json(&[
        (x0 - 100.0, y0 + 100.0),
        (x0 + 3000.0, y0 + 100.0),
        (x0 + 3000.0, y0 - 1100.0),
        (x0 - 100.0, y0 - 1100.0),
    ]);
    let bow_tie = polygon_json(&[(x0, y0), (x0 + 1000.0, y0 - 1000.0), (x0 + 1000.0, y0), (x0, y0 - 1000.0)]);
    let vast = polygon_json(&[(-1e308, -1e308), (1e308, -1e308), (1e308, 1e308), (-1e308, 1e308)]);
    let many: Vec<(f64, f64)> = (0..150_000)
        .map(|k| {
            let t = k as f64 / 150_000.0 * std::f64::consts::TAU;
            (x0 + 1000.0 + 900.0 * t.cos(), y0 - 500.0 + 400.0 * t.sin())
        })
        .collect();
    // A world rectangle in longitude and latitude (GeoJSON's own CRS).
    let world = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"id":"world","range":"western-norway"},"geometry":{"type":"Polygon","coordinates":[[[-180,-90],[180,-90],[180,90],[-180,90],[-180,-90]]]}}]}"#;
    std::fs::write(f.p("world.geojson"), world).unwrap();
    // A layer without a CRS: a Shapefile without its .prj.
    {
        use gdal::vector::{FieldDefn, Geometry, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
        let mut ds = gdal::DriverManager::get_driver_by_name("ESRI Shapefile")
            .unwrap()
            .create_vector_only(f.p("no_crs.shp"))
            .unwrap();
        let layer = ds
            .create_layer(LayerOptions { name: "no_crs", srs: None, ty: OGRwkbGeometryType::wkbPolygon, options: None })
            .unwrap();
        FieldDefn::new("range", OGRFieldType::OFTString).unwrap().add_to_layer(&layer).unwrap();
        let wkt = format!(
            "POLYGON (({} {}, {} {}, {} {}, {} {}))",
            x0 - 100.0,
            y0 + 100.0,
            x0 + 3000.0,
            y0 + 100.0,
            x0 + 3000.0,
            y0 - 1100.0,
            x0 - 100.0,
            y0 + 100.0
        );
        let mut feature = gdal::vector::Feature::new(layer.defn()).unwrap();
        feature.set_field_string(0, "western-norway").unwrap();
        feature.set_geometry(Geometry::from_wkt(&wkt).unwrap()).unwrap();
        feature.create(&layer).unwrap();
    }
    assert!(!f.p("no_crs.prj").exists());
    let ranges = |layer: String| with(&f.base(), &["--ranges", &layer]);
    let mut cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            ranges(region(&f, "null.geojson", "null", "western-norway")),
            vec!["ranges layer ", "polygon r1 has no geometry"],
        ),
        (
            ranges(region(&f, "empty.geojson", r#"{"type":"Polygon","coordinates":[]}"#, "western-norway")),
            // GDAL reads a polygon of no rings as no geometry at all.
            vec!["polygon r1 has ", " geometry: draw it, or delete the feature"],
        ),
        (
            ranges(region(
                &f,
                "line.geojson",
                r#"{"type":"LineString","coordinates":[[0,0],[1,1]]}"#,
                "western-norway",
            )),
            vec!["polygon r1 is a linestring, not a polygon"],
        ),
        (ranges(f.s("no_crs.shp")), vec!["no_crs.shp: has no CRS", "-a_srs"]),
        (
            ranges(region(&f, "bow_tie.geojson", &bow_tie, "western-norway")),
            vec!["polygon r1 is not a valid polygon (", "Fix Geometries"],
        ),
        (
            ranges(region(&f, "vast.geojson", &vast, "western-norway")),
            vec!["polygon r1's vertex (", "lies outside the area where EPSG:32632"],
        ),
        (ranges(f.s("world.geojson")), vec!["polygon world reaches far beyond the DEM's CRS"]),
        (
            ranges(region(&f, "many.geojson", &polygon_json(&many), "western-norway")),
            vec!["has more than the 100000 vertices a polygon may have"],
        ),
    ];
    // A FIFO (Unix: Windows has none in its file system).
    if cfg!(unix) {
        let fifo = f.p("fifo.json");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success(), "mkfifo");
        cases.push((
            ranges(region(&f, "fifo_range.geojson", &square, "fifo.json")),
            vec!["fifo.json: is a FIFO, not a file"],
        ));
    }
    for (args, _) in &cases {
        assert!(args.len() == 6);
    }
    refused_or_each_path(&f, &cases);
}

/// A server on loopback that answers every connection with `reply` (none:
/// it holds the connection and says nothing); counts the connections.
fn server(reply: Option<&'static [u8]>) -> (u16, std::sync::Arc<std::sync::atomic::AtomicUsize>) {
    use std::io::{Read, Write};
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let count = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let seen = count.clone();
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for mut c in listener.incoming().flatten() {
            seen.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            if let Some(reply) = reply {
                let mut buf = [0u8; 4096];
                let _ = c.read(&mut buf);
                let _ = c.write_all(reply);
            }
            held.push(c);
        }
    });
    (port, count)
}

#[test]
fn messages_name_the_fault_in_words_and_reach_no_host_unasked() {
    let f = Fixture::new();
    let (x, y) = map(20.0, 50.0);
    let (x1, y1) = map(2300.0, 50.0);
    let line = format!(
        r#"{{"type":"Feature","properties":{{"id":"a"}},"geometry":{{"type":"LineString","coordinates":[[{x},{y}],[{x1},{y1}]]}}}}"#
    );
    let write = |name: &str, text: String| {
        std::fs::write(f.p(name), text).unwrap();
        f.s(name)
    };
    let unknown = write(
        "unknown_crs.geojson",
        format!(
            r#"{{"type":"FeatureCollection","crs":{{"type":"name","properties":{{"name":"urn:ogc:def:crs:EPSG::99999999"}}}},"features":[{line}]}}"#
        ),
    );
    let (port, connections) = server(None);
    let link = write(
        "link_crs.geojson",
        format!(
            r#"{{"type":"FeatureCollection","crs":{{"type":"link","properties":{{"href":"http://127.0.0.1:{port}/crs.wkt","type":"ogcwkt"}}}},"features":[{line}]}}"#
        ),
    );
    let (garbage_port, _) = server(Some(b"this is no HTTP at all\r\n\r\n"));
    let garbage_dem = format!("/vsicurl/http://127.0.0.1:{garbage_port}/dem.tif");
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            vec!["--dem".into(), f.s("dem.tif"), "--paths".into(), unknown],
            vec!["unknown_crs.geojson: names a CRS that PROJ does not know", "-a_srs"],
        ),
        (
            vec!["--dem".into(), f.s("dem.tif"), "--paths".into(), link],
            vec!["link_crs.geojson: gives its CRS as a link", "by name instead"],
        ),
        (
            with(&f.base(), &["--dem-crs", "EPSG:999999"]),
            vec!["cannot understand the CRS 'EPSG:999999' (", "give it as EPSG:N"],
        ),
        (
            vec!["--dem".into(), garbage_dem, "--paths".into(), f.s("paths.gpkg")],
            vec!["dem.tif: gave no answer over HTTP, none at all or one that is not HTTP (GDAL: ", "check the address"],
        ),
    ];
    refused(&f, &cases);
    assert_eq!(connections.load(std::sync::atomic::Ordering::SeqCst), 0, "the CRS's link was fetched");
    let r = f.run_in("out", &with(&f.base(), &["--dem-crs", "EPSG:999999"]));
    assert!(!r.stderr.contains("OGR method") && !r.stderr.contains("returned error"), "{}", r.stderr);
}

#[test]
fn a_gumbel_run_takes_a_fit_file_without_a_regression() {
    let f = Fixture::new();
    std::fs::write(
        f.p("gumbel_only.json"),
        r#"{"gumbel": {"u": 0.14, "b": 0.08, "n": 30, "r": 0.98, "method": "least squares"}}"#,
    )
    .unwrap();
    let r = f.run_in("out", &with(&f.base(), &["--fit", &f.s("gumbel_only.json"), "--p", "0.5"]));
    assert_eq!(r.code, 0, "{}", r.stderr);
    let rows = read_csv(&f.p("out/runout.csv"));
    // x_p at p = 0.5: u - b ln(-ln 0.5) = 0.14 + 0.08 x 0.3665.
    assert!((num(&rows[0], "x_p") - (0.14 - 0.08 * (-(0.5f64.ln())).ln())).abs() < 1e-4, "{:?}", rows[0]);
    let r = f.run_in("out2", &with(&f.base(), &["--fit", &f.s("gumbel_only.json"), "--model", "ab-fit"]));
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("its alpha-beta regression is unusable (the file holds no regression)"), "{}", r.stderr);
}

#[test]
fn a_vast_number_is_shown_short_in_a_paths_status() {
    let f = Fixture::new();
    let layer = f.geojson(
        "paths.geojson",
        &[
            feature("vast_beta", &[(20.0, 50.0), (2300.0, 50.0)], r#""beta_x_m": -1e308"#),
            feature("vast_vertex", &[(20.0, 80.0), (1e300, 80.0)], ""),
        ],
    );
    let r = f.run_in("out", &["--dem".into(), f.s("dem.tif"), "--paths".into(), layer]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let paths = read_csv(&f.p("out/paths.csv"));
    for p in &paths {
        assert!(!p["status"].contains(&"0".repeat(20)), "{}: {}", p["path_id"], p["status"]);
        assert!(p["status"] != "ok", "{}", p["path_id"]);
    }
    assert!(paths[0]["status"].contains("beta_x_m = -1e308 must be more than 0 m"), "{}", paths[0]["status"]);
    assert!(!r.stderr.contains(&"0".repeat(20)), "{}", r.stderr);
}

/// A path whose drawn end lies on a DEM hole: which end is its top is not
/// known then, so the message names the end, not a distance "along the
/// path" from an end that may be its foot (a path drawn uphill, 2.3 km,
/// its top on the hole, was said to have nodata "2280 m along" it).
#[test]
fn a_hole_at_a_paths_end_is_named_by_the_end() {
    let f = Fixture::new();
    // The fixture's slope with a hole of 30 m round (40, 60) near its top.
    write_dem(&f.p("holed.tif"), &DemSpec { rows: 200, ..DemSpec::default() }, |u, v| {
        if (u - 40.0).abs() < 15.0 && (v - 60.0).abs() < 15.0 {
            -9999.0
        } else {
            2000.0 - T30 * u.min(1000.0)
        }
    });
    // Drawn uphill, from the foot to the hole at the top.
    write_lines(&f.p("uphill.gpkg"), Some(EPSG), &[line("up", &[(2300.0, 60.0), (40.0, 60.0)])]);
    let r = f.run_in("out", &["--dem".into(), f.s("holed.tif"), "--paths".into(), f.s("uphill.gpkg")]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let status = read_csv(&f.p("out/paths.csv"))[0]["status"].clone();
    assert!(status.starts_with("DEM has nodata under the path's last vertex as drawn, at ("), "{status}");
    assert!(!status.contains("m along"), "{status}");
}
