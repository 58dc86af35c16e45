//! Regional-run benchmark: a large DEM (default 6000 x 6000 cells of 2.5 m,
//! a 15 km square, 144 MB of Float32) and a few thousand paths, run through
//! the `runout` binary with 1 and 2 threads. Prints wall time, paths per
//! second and the run's peak memory (max RSS).
//!
//!     cargo bench --bench regional              # defaults
//!     RUNOUT_BENCH_CELLS=4000 RUNOUT_BENCH_PATHS=1000 cargo bench --bench regional

use gdal::raster::Buffer;
use gdal::spatial_ref::SpatialRef;
use gdal::vector::{FieldDefn, Geometry, LayerAccess, LayerOptions, OGRFieldType, OGRwkbGeometryType};
use gdal::DriverManager;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

const CELL: f64 = 2.5;
const X0: f64 = 600_000.0;
const Y0: f64 = 5_300_000.0;
/// Slopes repeat every 3 km across the map; each holds 2.4 km paths.
const PERIOD: f64 = 3000.0;

fn env(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn terrain(u: f64, v: f64) -> f64 {
    let x = u % PERIOD;
    let b = 0.9;
    let a = (b - 0.176) / 2400.0;
    2800.0 - b * x + a * x * x + 15.0 * (v / 350.0).sin() + 4.0 * (u / 90.0).cos()
}

fn write_dem(path: &Path, cells: usize) {
    let driver = DriverManager::get_driver_by_name("GTiff").unwrap();
    let opts = gdal::raster::RasterCreationOptions::from_iter(["TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256"]);
    let mut ds = driver.create_with_band_type_with_options::<f32, _>(path, cells, cells, 1, &opts).unwrap();
    ds.set_geo_transform(&[X0, CELL, 0.0, Y0, 0.0, -CELL]).unwrap();
    ds.set_spatial_ref(&SpatialRef::from_epsg(32632).unwrap()).unwrap();
    let mut band = ds.rasterband(1).unwrap();
    let rows_per_write = 256;
    for r0 in (0..cells).step_by(rows_per_write) {
        let h = rows_per_write.min(cells - r0);
        let mut data = Vec::with_capacity(cells * h);
        for r in r0..r0 + h {
            for c in 0..cells {
                data.push(terrain((c as f64 + 0.5) * CELL, (r as f64 + 0.5) * CELL) as f32);
            }
        }
        let mut buf = Buffer::new((cells, h), data);
        band.write((0, r0 as isize), (cells, h), &mut buf).unwrap();
    }
}

fn write_paths(path: &Path, cells: usize, count: usize) -> usize {
    let size = cells as f64 * CELL;
    let columns = ((size / PERIOD).floor() as usize).max(1);
    let per_column = count.div_ceil(columns);
    let spacing = (size - 100.0) / per_column as f64;
    let mut ds = DriverManager::get_driver_by_name("GPKG").unwrap().create_vector_only(path).unwrap();
    let srs = SpatialRef::from_epsg(32632).unwrap();
    let mut txn = ds.start_transaction().unwrap();
    let layer = txn
        .create_layer(LayerOptions {
            name: "paths",
            srs: Some(&srs),
            ty: OGRwkbGeometryType::wkbLineString,
            options: None,
        })
        .unwrap();
    FieldDefn::new("id", OGRFieldType::OFTString).unwrap().add_to_layer(&layer).unwrap();
    let mut n = 0;
    for col in 0..columns {
        for k in 0..per_column {
            if n == count {
                break;
            }
            let v = 50.0 + spacing * k as f64;
            let u0 = col as f64 * PERIOD + 20.0;
            let mut g = Geometry::empty(OGRwkbGeometryType::wkbLineString).unwrap();
            // A gently bending centreline down the slope.
            for j in 0..=12 {
                let u = u0 + 200.0 * j as f64;
                g.add_point_2d((X0 + u, Y0 - v - 30.0 * (j as f64 / 3.0).sin()));
            }
            let mut f = gdal::vector::Feature::new(layer.defn()).unwrap();
            f.set_field_string(0, &format!("p{n}")).unwrap();
            f.set_geometry(g).unwrap();
            f.create(&layer).unwrap();
            n += 1;
        }
    }
    txn.commit().unwrap();
    n
}

/// Peak resident memory of the largest finished child process (MiB).
fn children_max_rss_mib() -> f64 {
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    usage.ru_maxrss as f64 / 1024.0
}

struct DirRef(std::path::PathBuf);
impl DirRef {
    fn path(&self) -> &Path {
        &self.0
    }
}

fn main() {
    let cells = env("RUNOUT_BENCH_CELLS", 6000);
    let count = env("RUNOUT_BENCH_PATHS", 3000);
    let dir = tempfile::tempdir().unwrap();
    // RUNOUT_BENCH_KEEP=1 keeps the inputs and outputs for a look.
    let dir_path = if std::env::var_os("RUNOUT_BENCH_KEEP").is_some() { dir.keep() } else { dir.path().to_path_buf() };
    let dir = DirRef(dir_path);
    let dem = dir.path().join("dem.tif");
    let paths = dir.path().join("paths.gpkg");
    let t = Instant::now();
    write_dem(&dem, cells);
    let n = write_paths(&paths, cells, count);
    let dem_mib = std::fs::metadata(&dem).unwrap().len() as f64 / 1048576.0;
    println!(
        "DEM {cells} x {cells} cells of {CELL} m ({dem_mib:.0} MiB Float32), {n} paths of 2.4 km: made in {:.1} s",
        t.elapsed().as_secs_f64()
    );
    let exe = env!("CARGO_BIN_EXE_runout");
    for threads in [1, 2] {
        let out = dir.path().join(format!("out{threads}"));
        let t = Instant::now();
        let o = Command::new(exe)
            .args(["run", "--dem", dem.to_str().unwrap(), "--paths", paths.to_str().unwrap(), "--zone-width", "50"])
            .args(["--threads", &threads.to_string(), "--out", out.to_str().unwrap()])
            .env("CI", "1")
            .output()
            .unwrap();
        let secs = t.elapsed().as_secs_f64();
        assert!(o.status.code() == Some(0) || o.status.code() == Some(2), "{}", String::from_utf8_lossy(&o.stderr));
        let failed = String::from_utf8_lossy(&o.stderr).lines().filter(|l| l.starts_with("error:")).count();
        println!(
            "threads {threads}: {secs:.2} s, {:.0} paths/s, peak RSS so far {:.0} MiB, {failed} per-path errors; {}",
            n as f64 / secs,
            children_max_rss_mib(),
            String::from_utf8_lossy(&o.stdout).trim()
        );
    }
    let same = ["paths.csv", "runout.csv", "speeds.csv", "runout.gpkg"].iter().all(|f| {
        std::fs::read(dir.path().join("out1").join(f)).unwrap()
            == std::fs::read(dir.path().join("out2").join(f)).unwrap()
    });
    println!("outputs identical with 1 and 2 threads: {same}");
}
