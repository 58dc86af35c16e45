//! Regional-run benchmark. Makes, from a fixed seed, a regional case: a
//! tiled, compressed GeoTIFF of avalanche terrain (columns of slopes with
//! beta from 20 to 50 degrees, valleys and ridges across them, noise) with
//! path lines of 2 to 5 km down its slopes and a split point for each, then
//! runs the `runout` binary on it (5 probabilities, both drag bounds, all
//! outputs but plots) and prints, for the machine it runs on:
//! - wall time for each path count (linear in the count?),
//! - 1 and 2 threads at the largest count, and the speed-up,
//! - each run's peak memory (max RSS of the child),
//! - the I/O floor: reading only the DEM blocks the paths touch plus writing
//!   the run's bytes, and the full run's ratio to it,
//! - the GeoPackage floor (GDAL copying the run's runout.gpkg), a run with
//!   GeoJSON map layers only, and 2 shards merged.
//!
//! Commands:
//!
//!     cargo bench --bench regional                      # about 1.5 minutes: 4000 x 4000 cells, 500 to 2000 paths
//!     RUNOUT_BENCH_FULL=1 cargo bench --bench regional  # about 6 minutes: 10 000 x 10 000 cells of 5 m, 2 500 / 5 000 / 10 000 paths
//!     RUNOUT_BENCH_KEEP=1 ...                            # keep the case and the outputs (path printed)
//!     RUNOUT_BENCH_ROOT=1 cargo bench --bench regional --features bundled   # as root: every run in a root
//!                                                        # folder holding only `runout dist` and the C runtime

use gdal::raster::Buffer;
use gdal::spatial_ref::SpatialRef;
use gdal::vector::{FieldDefn, Geometry, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
use gdal::{Dataset, DriverManager};
use std::path::Path;
use std::process::Command;
use std::time::Instant;

const CELL: f64 = 5.0;
const X0: f64 = 400_000.0;
const Y0: f64 = 5_300_000.0;
/// Each column of slopes is this wide (m, along the fall line, east).
const COLUMN: f64 = 6000.0;

/// SplitMix64: a small, fixed generator, so the case is the same everywhere.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// One column of slopes: z = H - b(v) x + a(v) x^2 down the fall line, its
/// slope falling to 10 degrees at `x_beta`, so beta = atan((b + tan 10) / 2).
#[derive(Clone, Copy)]
struct Column {
    top: f64,
    beta_deg: f64,
    beta_wave: f64,
    x_beta: f64,
    valley_amp: f64,
    valley_len: f64,
}

struct Terrain {
    columns: Vec<Column>,
}

fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

impl Terrain {
    fn new(cells: usize, rng: &mut Rng) -> Terrain {
        // Whole columns only: every path fits on its slope.
        let n = (((cells as f64 * CELL) / COLUMN).floor() as usize).max(1);
        let columns = (0..n)
            .map(|_| Column {
                top: rng.range(2600.0, 3400.0),
                beta_deg: rng.range(24.0, 46.0),
                beta_wave: rng.range(2000.0, 9000.0),
                x_beta: rng.range(1400.0, 3400.0),
                valley_amp: rng.range(15.0, 70.0),
                valley_len: rng.range(500.0, 1600.0),
            })
            .collect();
        Terrain { columns }
    }

    /// The column at `u` and the distance down it.
    fn column(&self, u: f64) -> (Column, f64) {
        let k = ((u / COLUMN) as usize).min(self.columns.len() - 1);
        (self.columns[k], u - k as f64 * COLUMN)
    }

    /// beta of a column at `v`: its own, waving by 4 degrees across it.
    fn beta_at(c: &Column, v: f64) -> f64 {
        (c.beta_deg + 4.0 * (std::f64::consts::TAU * v / c.beta_wave).sin()).clamp(20.0, 50.0)
    }

    /// Elevation at (u east, v south) metres from the top-left corner.
    fn z(&self, u: f64, v: f64) -> f64 {
        let (c, x) = self.column(u);
        let b = 2.0 * tan(Terrain::beta_at(&c, v)) - tan(10.0);
        let a = (b - tan(10.0)) / (2.0 * c.x_beta);
        // Past the run-out zone the floor stays level, no counter-slope.
        let xs = x.min(b / (2.0 * a) * 0.98);
        let slope = c.top - b * xs + a * xs * xs - 0.02 * (x - xs);
        let valleys = c.valley_amp * (std::f64::consts::TAU * v / c.valley_len).cos() * (x / 1500.0).min(1.0);
        let noise = 2.5 * (u / 73.0).sin() * (v / 61.0).cos() + 1.5 * ((u + 2.0 * v) / 37.0).sin();
        slope + valleys + noise
    }
}

fn write_dem(path: &Path, cells: usize, terrain: &Terrain) {
    let driver = DriverManager::get_driver_by_name("GTiff").unwrap();
    let opts = gdal::raster::RasterCreationOptions::from_iter([
        "TILED=YES",
        "BLOCKXSIZE=256",
        "BLOCKYSIZE=256",
        "COMPRESS=DEFLATE",
        "PREDICTOR=3",
        "NUM_THREADS=ALL_CPUS",
        "BIGTIFF=IF_SAFER",
    ]);
    let mut ds = driver.create_with_band_type_with_options::<f32, _>(path, cells, cells, 1, &opts).unwrap();
    ds.set_geo_transform(&[X0, CELL, 0.0, Y0, 0.0, -CELL]).unwrap();
    ds.set_spatial_ref(&SpatialRef::from_epsg(32632).unwrap()).unwrap();
    let mut band = ds.rasterband(1).unwrap();
    for r0 in (0..cells).step_by(256) {
        let h = 256.min(cells - r0);
        let mut data = Vec::with_capacity(cells * h);
        for r in r0..r0 + h {
            for c in 0..cells {
                data.push(terrain.z((c as f64 + 0.5) * CELL, (r as f64 + 0.5) * CELL) as f32);
            }
        }
        let mut buf = Buffer::new((cells, h), data);
        band.write((0, r0 as isize), (cells, h), &mut buf).unwrap();
    }
}

/// A path: its vertices (u, v) and its split point.
struct PathLine {
    id: String,
    pts: Vec<(f64, f64)>,
    split: (f64, f64),
}

/// `count` paths, 2 to 5 km, spread over the columns, gently bending.
fn make_paths(cells: usize, count: usize, terrain: &Terrain, rng: &mut Rng) -> Vec<PathLine> {
    let size = cells as f64 * CELL;
    let columns = terrain.columns.len();
    let per_column = count.div_ceil(columns);
    let spacing = (size - 200.0) / per_column as f64;
    let mut out = Vec::with_capacity(count);
    'all: for k in 0..columns {
        let c = terrain.columns[k];
        for j in 0..per_column {
            if out.len() == count {
                break 'all;
            }
            let v = 100.0 + spacing * (j as f64 + 0.5);
            // At least 50 m into the column: its top edge is a cliff down to
            // the column before, which no profile may cross (docs/science.md
            // section 1: steps over 80 degrees are not terrain).
            let start = rng.range(50.0, 300.0);
            // Down past the beta point into the run-out zone, 2 to 5 km long.
            // Far enough past beta for the p = 0.99 run-out (about half of X_beta).
            let end = (c.x_beta + rng.range(1500.0, 2000.0)).clamp(start + 2000.0, start + 5000.0).min(COLUMN - 50.0);
            let u0 = k as f64 * COLUMN;
            // Neighbours never meet: each bends by under 0.4 of the spacing
            // (60 m at most), so that no two paths cross and no split point
            // lies nearer another path than its own.
            let reach = (0.4 * spacing).min(60.0);
            let bend = rng.range(-reach, reach);
            let pts: Vec<(f64, f64)> = (0..=16)
                .map(|i| {
                    let t = i as f64 / 16.0;
                    (u0 + start + (end - start) * t, v + bend * (std::f64::consts::PI * t).sin())
                })
                .collect();
            let ts = (c.x_beta - 250.0 - start) / (end - start);
            let split = (u0 + start + (end - start) * ts, v + bend * (std::f64::consts::PI * ts).sin());
            out.push(PathLine { id: format!("p{}", out.len()), pts, split });
        }
    }
    out
}

fn map((u, v): (f64, f64)) -> (f64, f64) {
    (X0 + u, Y0 - v)
}

fn write_layers(paths_file: &Path, split_file: &Path, paths: &[PathLine]) {
    let srs = SpatialRef::from_epsg(32632).unwrap();
    for (file, lines) in [(paths_file, true), (split_file, false)] {
        let mut ds = DriverManager::get_driver_by_name("GPKG").unwrap().create_vector_only(file).unwrap();
        let mut txn = ds.start_transaction().unwrap();
        let ty = if lines { OGRwkbGeometryType::wkbLineString } else { OGRwkbGeometryType::wkbPoint };
        let name = if lines { "paths" } else { "split_points" };
        let layer = txn.create_layer(LayerOptions { name, srs: Some(&srs), ty, options: None }).unwrap();
        FieldDefn::new("id", OGRFieldType::OFTString).unwrap().add_to_layer(&layer).unwrap();
        for p in paths {
            let mut g = Geometry::empty(ty).unwrap();
            if lines {
                for &q in &p.pts {
                    g.add_point_2d(map(q));
                }
            } else {
                g.add_point_2d(map(p.split));
            }
            let mut f = gdal::vector::Feature::new(layer.defn()).unwrap();
            f.set_field_string(0, &p.id).unwrap();
            f.set_geometry(g).unwrap();
            f.create(&layer).unwrap();
        }
        txn.commit().unwrap();
    }
}

/// With `RUNOUT_BENCH_ROOT` set: the root folder every run happens in,
/// holding `runout dist`'s folder in /opt/runout, the shared libraries
/// `ldd` lists and, in /work, the case. None: runs are plain.
static ROOT: std::sync::OnceLock<Option<std::path::PathBuf>> = std::sync::OnceLock::new();

/// Makes the root folder under `dir` (see ROOT) and returns where the case goes.
fn make_root(dir: &Path) -> std::path::PathBuf {
    let root = dir.join("root");
    let o = Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["dist", "--out"])
        .arg(root.join("opt/runout"))
        .output()
        .unwrap();
    assert!(o.status.success(), "runout dist: {}", String::from_utf8_lossy(&o.stderr));
    let ldd = Command::new("ldd").arg(root.join("opt/runout/runout")).output().unwrap();
    for lib in
        String::from_utf8_lossy(&ldd.stdout).lines().filter_map(|l| l.split_whitespace().find(|w| w.starts_with('/')))
    {
        let at = root.join(&lib[1..]);
        std::fs::create_dir_all(at.parent().unwrap()).unwrap();
        std::fs::copy(lib, at).unwrap();
    }
    let work = root.join("work");
    std::fs::create_dir_all(&work).unwrap();
    println!(
        "every run in the root folder {} (runout dist and the shared libraries ldd lists, nothing else)",
        root.display()
    );
    ROOT.set(Some(root)).unwrap();
    work
}

/// Runs the binary; returns wall seconds, its peak memory (MiB), its
/// stdout and, with `timing`, its stderr with the `RUNOUT_TIMING` lines.
/// The peak is the child's VmHWM in /proc, polled while it runs: the
/// kernel's max RSS of a child counts the parent's memory at the fork, and
/// this bench's own memory (the case) is large.
fn run_timed(args: &[&str], timing: bool) -> (f64, f64, String, String) {
    let t = Instant::now();
    let mut command = match ROOT.get().cloned().flatten() {
        Some(root) => {
            let chroot = ["/usr/sbin/chroot", "/usr/bin/chroot"].into_iter().find(|p| Path::new(p).is_file()).unwrap();
            let mut c = Command::new(chroot);
            c.arg(&root).arg("/opt/runout/runout").env_clear();
            let inside = |a: &&str| a.strip_prefix(root.to_str().unwrap()).unwrap_or(a).to_string();
            c.args(args.iter().map(inside));
            c
        }
        None => {
            let mut c = Command::new(env!("CARGO_BIN_EXE_runout"));
            c.args(args);
            c
        }
    };
    command.env("CI", "1").stdout(std::process::Stdio::piped());
    if timing {
        command.env("RUNOUT_TIMING", "1").stderr(std::process::Stdio::piped());
    } else {
        command.stderr(std::process::Stdio::null());
    }
    let mut child = command.spawn().unwrap();
    let stderr = child.stderr.take().map(|mut e| {
        std::thread::spawn(move || {
            let mut text = String::new();
            let _ = std::io::Read::read_to_string(&mut e, &mut text);
            text
        })
    });
    let status_file = format!("/proc/{}/status", child.id());
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = done.clone();
    let poll = std::thread::spawn(move || {
        let mut peak_kb = 0u64;
        while !flag.load(std::sync::atomic::Ordering::Relaxed) {
            if let Ok(s) = std::fs::read_to_string(&status_file) {
                if let Some(kb) = s
                    .lines()
                    .find_map(|l| l.strip_prefix("VmHWM:"))
                    .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
                {
                    peak_kb = peak_kb.max(kb);
                }
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        peak_kb
    });
    let mut text = String::new();
    std::io::Read::read_to_string(child.stdout.as_mut().unwrap(), &mut text).unwrap();
    child.wait().unwrap();
    let secs = t.elapsed().as_secs_f64();
    done.store(true, std::sync::atomic::Ordering::Relaxed);
    let peak_kb = poll.join().unwrap();
    let stderr = stderr.map(|h| h.join().unwrap()).unwrap_or_default();
    (secs, peak_kb as f64 / 1024.0, text.trim().to_string(), stderr)
}

/// Reads every DEM block (256 x 256) that some path's bounding box touches, once.
fn read_touched_blocks(dem: &Path, paths: &[PathLine]) -> (f64, usize) {
    let t = Instant::now();
    let ds = Dataset::open(dem).unwrap();
    let band = ds.rasterband(1).unwrap();
    let (cols, rows) = ds.raster_size();
    let mut blocks = std::collections::BTreeSet::new();
    for p in paths {
        let (u0, u1) = p.pts.iter().fold((f64::MAX, f64::MIN), |(a, b), q| (a.min(q.0), b.max(q.0)));
        let (v0, v1) = p.pts.iter().fold((f64::MAX, f64::MIN), |(a, b), q| (a.min(q.1), b.max(q.1)));
        for bc in ((u0 / CELL) as usize / 256)..=((u1 / CELL) as usize / 256).min((cols - 1) / 256) {
            for br in ((v0 / CELL) as usize / 256)..=((v1 / CELL) as usize / 256).min((rows - 1) / 256) {
                blocks.insert((bc, br));
            }
        }
    }
    for &(bc, br) in &blocks {
        let (w, h) = (256.min(cols - bc * 256), 256.min(rows - br * 256));
        let _: Buffer<f32> = band.read_as(((bc * 256) as isize, (br * 256) as isize), (w, h), (w, h), None).unwrap();
    }
    (t.elapsed().as_secs_f64(), blocks.len())
}

/// `runout run` on the case: 5 probabilities, both drag bounds, zone
/// polygons 60 m wide, all outputs but plots, with `extra` flags.
/// One run of the case; its wall seconds, peak MiB, summary line and
/// `RUNOUT_TIMING` lines.
fn run_case(
    dem: &Path,
    paths: &Path,
    split: &Path,
    threads: usize,
    extra: &[&str],
    out: &Path,
) -> (f64, f64, String, String) {
    let threads = threads.to_string();
    let mut args = vec![
        "run",
        "--dem",
        dem.to_str().unwrap(),
        "--paths",
        paths.to_str().unwrap(),
        "--split-points",
        split.to_str().unwrap(),
        "--p",
        "0.5,0.8,0.9,0.95,0.99",
        "--zone-width",
        "60",
        "--plots",
        "false",
        "--threads",
        &threads,
    ];
    args.extend(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    run_timed(&args, true)
}

/// GDAL's own time to write the run's GeoPackage, every feature and its
/// spatial index: the GDAL runout links (3.6 in the system build, 3.12 in
/// the bundled one) copying it in this process, as `ogr2ogr` does (one
/// SQLite writer, as the run has). From GDAL 3.8 the copy goes through
/// GDAL's Arrow batches; it is timed both ways. `runout_s` is the run's
/// own GeoPackage time (inserts and closing), printed beside.
fn geopackage_floor(out: &Path, dir: &Path, runout_s: Option<f64>) -> f64 {
    let version = gdal::version::version_info("RELEASE_NAME");
    let mut best = f64::INFINITY;
    for arrow in ["YES", "NO"] {
        let copy = dir.join(format!("floor-{arrow}.gpkg"));
        gdal::config::set_config_option("OGR2OGR_USE_ARROW_API", arrow).unwrap();
        let t = Instant::now();
        let ok = gdal_copy(&out.join("runout.gpkg"), &copy);
        let secs = t.elapsed().as_secs_f64();
        if !ok {
            println!("GeoPackage floor: GDAL {version} could not copy runout.gpkg");
            return f64::NAN;
        }
        best = best.min(secs);
        println!(
            "GeoPackage floor: GDAL {version} writes the run's runout.gpkg ({:.0} MiB) with its spatial indexes in {secs:.2} s ({})",
            std::fs::metadata(&copy).map_or(0.0, |m| m.len() as f64 / 1048576.0),
            if arrow == "YES" { "Arrow batches where GDAL takes them" } else { "feature by feature" }
        );
        let _ = std::fs::remove_file(copy);
    }
    if let Some(r) = runout_s {
        println!("runout's own GeoPackage time in the run (its thread's CPU time on the inserts beside 2 computing workers, and closing): {r:.2} s, {:.2} times GDAL's best", r / best);
    }
    best
}

/// `src` copied into a new GeoPackage `dst` by GDAL's ogr2ogr library.
fn gdal_copy(src: &Path, dst: &Path) -> bool {
    use std::ffi::CString;
    let src_ds = gdal::Dataset::open(src).unwrap();
    let args: Vec<CString> = ["-f", "GPKG"].iter().map(|a| CString::new(*a).unwrap()).collect();
    let mut argv: Vec<*mut std::ffi::c_char> = args.iter().map(|a| a.as_ptr() as *mut _).collect();
    argv.push(std::ptr::null_mut());
    let dst_c = CString::new(dst.to_str().unwrap()).unwrap();
    // SAFETY: NULL-terminated arguments that outlive the calls; one source
    // dataset handle that stays open; the result is closed here.
    unsafe {
        let opts = gdal_sys::GDALVectorTranslateOptionsNew(argv.as_mut_ptr(), std::ptr::null_mut());
        let mut src_h = src_ds.c_dataset();
        let mut usage = 0;
        let out = gdal_sys::GDALVectorTranslate(dst_c.as_ptr(), std::ptr::null_mut(), 1, &mut src_h, opts, &mut usage);
        gdal_sys::GDALVectorTranslateOptionsFree(opts);
        if out.is_null() {
            return false;
        }
        gdal_sys::GDALClose(out);
    }
    true
}

/// The run's own GeoPackage seconds from its `RUNOUT_TIMING` lines: the
/// CPU time of the thread's inserts (its wall time on 2 cores includes
/// waiting for a core while the workers compute) and the closing (the
/// spatial indexes, built when every other writer is done).
fn runout_gpkg_seconds(stderr: &str) -> Option<f64> {
    let secs = |what: &str| -> Option<f64> {
        let line = stderr.lines().find(|l| l.starts_with(&format!("timing: runout.gpkg ({what}")))?;
        line.rsplit(": ").next()?.trim_end_matches(" s writing").parse().ok()
    };
    Some(secs("inserts, that thread's CPU time")? + secs("closed")?)
}

/// The same run as 2 shards, one after the other on this machine (on a
/// cluster they run side by side), then merged: the time of each, the
/// bytes a shard keeps per path for the merge, and whether the merged run
/// is the single run.
/// `gdal_best`: GDAL's own time for the run's GeoPackage, printed beside
/// the merge's (which writes the same file with no science beside it).
fn shards_and_merge(dem: &Path, paths: &Path, split: &Path, dir: &Path, whole: &Path, count: usize, gdal_best: f64) {
    let mut shard_dirs = Vec::new();
    let mut kept = 0;
    let mut line = Vec::new();
    for k in 1..=2 {
        let out = dir.join(format!("shard-{k}"));
        let shard = format!("{k}/2");
        let (secs, rss, _, _) = run_case(dem, paths, split, 2, &["--shard", &shard], &out);
        kept += std::fs::metadata(out.join("runout-shard.bin")).unwrap().len();
        line.push(format!("shard {shard} {secs:.2} s ({rss:.0} MiB)"));
        shard_dirs.push(out);
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge"];
    args.extend(shard_dirs.iter().map(|d| d.to_str().unwrap()));
    args.extend(["--threads", "2", "--out", merged.to_str().unwrap()]);
    let (secs, rss, _, timing) = run_timed(&args, true);
    if let Some(r) = runout_gpkg_seconds(&timing) {
        println!(
            "runout's own GeoPackage time in the merge (the same file, no science beside it; its thread's CPU time on the inserts, and closing): {r:.2} s, {:.2} times GDAL's best",
            r / gdal_best
        );
    }
    // A merge that failed (a full disk: the full case needs some 20 GB)
    // leaves no folder: said, not a panic.
    let same = ["paths.csv", "runout.csv", "speeds.csv", "profiles.csv", "runout.gpkg", "report.html"]
        .iter()
        .all(|f| matches!((std::fs::read(whole.join(f)), std::fs::read(merged.join(f))), (Ok(a), Ok(b)) if untimed(&a) == untimed(&b)));
    if !merged.exists() {
        println!(
            "the merge wrote nothing: {}",
            timing.lines().rev().find(|l| l.starts_with("error")).unwrap_or("no error line")
        );
    }
    println!(
        "2 shards, 2 threads each: {}; merge {secs:.2} s ({rss:.0} MiB); a shard keeps {:.1} KB a path for the merge; merged run identical to the single run: {same}",
        line.join(", "),
        kept as f64 / count as f64 / 1000.0
    );
}

fn folder_bytes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                folder_bytes(&e.path())
            } else {
                e.metadata().unwrap().len()
            }
        })
        .sum()
}

/// Writes `bytes` to a file in 1 MiB pieces: the floor for writing the outputs.
fn write_bytes(path: &Path, bytes: u64) -> f64 {
    use std::io::Write;
    let t = Instant::now();
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let piece = vec![b'x'; 1 << 20];
    let mut left = bytes;
    while left > 0 {
        let n = left.min(piece.len() as u64) as usize;
        f.write_all(&piece[..n]).unwrap();
        left -= n as u64;
    }
    f.flush().unwrap();
    let s = t.elapsed().as_secs_f64();
    std::fs::remove_file(path).unwrap();
    s
}

/// Memory with the vertices: 100 of the case's paths drawn with 100 000
/// vertices each (the most a path may have), 10 million in the layer,
/// each line the same as its 16-vertex original. The target: under 400 MB.
fn dense_lines(dem: &Path, paths: &[PathLine], dir: &Path) {
    const VERTICES: usize = 100_000;
    let dense: Vec<PathLine> = paths
        .iter()
        .map(|p| {
            let pieces = p.pts.len() - 1;
            let pts = (0..VERTICES)
                .map(|i| {
                    let t = i as f64 / (VERTICES - 1) as f64 * pieces as f64;
                    let k = (t.floor() as usize).min(pieces - 1);
                    let (a, b, f) = (p.pts[k], p.pts[k + 1], t - k as f64);
                    (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
                })
                .collect();
            PathLine { id: p.id.clone(), pts, split: p.split }
        })
        .collect();
    let (pf, sf) = (dir.join("paths-dense.gpkg"), dir.join("split-dense.gpkg"));
    write_layers(&pf, &sf, &dense);
    let out = dir.join("out-dense");
    let (secs, rss, summary, _) = run_case(dem, &pf, &sf, 2, &[], &out);
    println!(
        "{} paths of {VERTICES} vertices ({} million in the layer), 2 threads: {secs:.2} s, peak memory {rss:.0} MiB (target under 400 MB); {summary}",
        dense.len(),
        dense.len() * VERTICES / 1_000_000
    );
}

fn main() {
    let full = std::env::var_os("RUNOUT_BENCH_FULL").is_some();
    let (cells, counts): (usize, Vec<usize>) =
        if full { (10_000, vec![2500, 5000, 10_000]) } else { (4000, vec![500, 1000, 2000]) };
    let dir = tempfile::tempdir().unwrap();
    let dir_path = if std::env::var_os("RUNOUT_BENCH_KEEP").is_some() { dir.keep() } else { dir.path().to_path_buf() };
    let dir_path = if std::env::var_os("RUNOUT_BENCH_ROOT").is_some() { make_root(&dir_path) } else { dir_path };
    println!(
        "runout: {}",
        String::from_utf8_lossy(&Command::new(env!("CARGO_BIN_EXE_runout")).arg("--version").output().unwrap().stdout)
            .trim()
    );
    let dem = dir_path.join("dem.tif");
    let mut rng = Rng(20_261_213);
    let t = Instant::now();
    let terrain = Terrain::new(cells, &mut rng);
    write_dem(&dem, cells, &terrain);
    let largest = *counts.last().unwrap();
    let all_paths = make_paths(cells, largest, &terrain, &mut rng);
    println!(
        "case: DEM {cells} x {cells} cells of {CELL} m (tiled, DEFLATE, {:.0} MiB), {} paths of 2 to 5 km with split points, seed 20261213: made in {:.1} s",
        std::fs::metadata(&dem).unwrap().len() as f64 / 1048576.0,
        all_paths.len(),
        t.elapsed().as_secs_f64()
    );
    println!("machine: {} cores", std::thread::available_parallelism().map_or(1, |n| n.get()));
    let mut per_path = Vec::new();
    for &count in &counts {
        assert_eq!(all_paths.len(), largest, "the case holds every path asked for");
        let paths = &all_paths[..count];
        let (pf, sf) = (dir_path.join(format!("paths-{count}.gpkg")), dir_path.join(format!("split-{count}.gpkg")));
        write_layers(&pf, &sf, paths);
        let threads: &[usize] = if count == largest { &[1, 2] } else { &[2] };
        let mut times = Vec::new();
        for &th in threads {
            let out = dir_path.join(format!("out-{count}-{th}"));
            let (secs, rss, summary, timing) = run_case(&dem, &pf, &sf, th, &[], &out);
            println!(
                "{count} paths, {th} threads: {secs:.2} s ({:.0} paths/s), peak memory {rss:.0} MiB; {summary}",
                paths.len() as f64 / secs
            );
            times.push((th, secs, out, timing));
        }
        let (_, secs, out, timed_stderr) = times.last().unwrap();
        per_path.push((count, secs / count as f64));
        if count == largest {
            let (one, two) = (times[0].1, times[1].1);
            println!("speed-up on 2 threads: {:.2} times", one / two);
            let same = ["paths.csv", "runout.csv", "speeds.csv", "runout.gpkg", "report.html"].iter().all(|f| {
                untimed(&std::fs::read(times[0].2.join(f)).unwrap())
                    == untimed(&std::fs::read(times[1].2.join(f)).unwrap())
            });
            println!("outputs identical with 1 and 2 threads: {same}");
            let (read_s, blocks) = read_touched_blocks(&dem, paths);
            let bytes = folder_bytes(out);
            let write_s = write_bytes(&dir_path.join("floor.bin"), bytes);
            println!(
                "I/O floor: reading the {blocks} DEM blocks the paths touch {read_s:.2} s + writing the run's {:.0} MiB {write_s:.2} s = {:.2} s; the 2-thread run is {:.1} times that",
                bytes as f64 / 1048576.0,
                read_s + write_s,
                secs / (read_s + write_s)
            );
            let gdal_best = geopackage_floor(out, &dir_path, runout_gpkg_seconds(timed_stderr));
            let geojson_out = dir_path.join(format!("out-{count}-geojson"));
            let (secs, rss, _, _) = run_case(&dem, &pf, &sf, 2, &["--vector-format", "geojson"], &geojson_out);
            println!(
                "{count} paths, 2 threads, map layers as GeoJSON only (no runout.gpkg, so no project): {secs:.2} s ({:.0} paths/s), peak memory {rss:.0} MiB",
                count as f64 / secs
            );
            shards_and_merge(&dem, &pf, &sf, &dir_path, out, count, gdal_best);
        }
    }
    dense_lines(&dem, &all_paths[..100], &dir_path);
    let line: Vec<String> = per_path.iter().map(|(n, s)| format!("{n}: {:.2} ms", s * 1000.0)).collect();
    println!("time per path (2 threads) by path count, linear if equal: {}", line.join(", "));
    if std::env::var_os("RUNOUT_BENCH_KEEP").is_some() {
        println!("kept in {}", dir_path.display());
    }
}

/// A file's bytes without report.html's run time (the one row that two
/// runs of the same inputs do not share).
fn untimed(bytes: &[u8]) -> Vec<u8> {
    let head: &[u8] = b"<tr><th class=\"t\">run at (UTC)</th><td class=\"t\">";
    match bytes.windows(head.len()).position(|w| w == head) {
        Some(at) => {
            let from = at + head.len();
            let to = from + bytes[from..].windows(5).position(|w| w == b"</td>").unwrap_or(0);
            [&bytes[..from], &bytes[to..]].concat()
        }
        None => bytes.to_vec(),
    }
}
