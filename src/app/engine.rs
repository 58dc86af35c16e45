//! The run: inputs in, every path through profile, beta point and run-out
//! model in parallel, results in input order.

use crate::science::analysis::{place, with_speeds, PathOverrides};
use crate::app::error::{fatal, FatalError};
use crate::io::input::{bad_input, Input, InputError};
use crate::outcome::{PathError, PathOutcome};
use crate::io::input::dem::{DemInfo, DemReader};
use crate::io::input::paths::{read_paths, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::split;
use crate::app::inputs::Inputs;
use crate::app::job::Job;
use crate::science::profile::{project_onto, stations, Elevation, Profile, ProfileError, SampleError};
use crate::app::progress::Reporter;
use geo::Coord;
use rayon::prelude::*;
use std::collections::HashMap;

/// Most profile points a path may have: a bound on what one path can
/// allocate, whatever its coordinates or the step.
pub const MAX_PROFILE_POINTS: usize = 1_000_000;

/// The outcome of a path that stopped at `error`.
fn failed(f: &VectorFeature, error: PathError) -> PathOutcome {
    PathOutcome {
        index: f.index,
        id: f.id.clone(),
        name: f.name.clone(),
        attributes: f.attributes.clone().unwrap_or_default(),
        reversed: false,
        line: None,
        profile: None,
        split_x: None,
        analysis: Err(error),
}
    }


/// What a run found before its paths: the DEM, the profile step, the
/// paths and their split points, and what is worth a warning.
pub struct Prepared {
    pub dem: DemInfo,
    /// The profile step used (m).
    pub ds: f64,
    pub features: Vec<VectorFeature>,
    splits: Vec<Vec<Coord<f64>>>,
    duplicate_of: HashMap<usize, usize>,
    pub warnings: Vec<String>,
    /// The whole layer's paths (every shard's), for `runout merge`.
    pub layer: crate::app::shard_file::LayerPrint,
    /// Time spent in each stage of the science, summed over the threads.
    pub stages: StageTimes,
}

/// Seconds spent bringing paths onto the terrain (DEM reads and profiles),
/// finding beta points and run-outs, and on speeds and zones, summed over
/// the worker threads.
#[derive(Debug, Default)]
pub struct StageTimes {
    profile_ns: std::sync::atomic::AtomicU64,
    runout_ns: std::sync::atomic::AtomicU64,
    speed_ns: std::sync::atomic::AtomicU64,
}

impl StageTimes {
    fn add(counter: &std::sync::atomic::AtomicU64, since: std::time::Instant) {
        counter.fetch_add(since.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
    }

    /// (profiles, beta and run-outs, speeds and zones) in seconds.
    pub fn seconds(&self) -> (f64, f64, f64) {
        let s = |c: &std::sync::atomic::AtomicU64| c.load(std::sync::atomic::Ordering::Relaxed) as f64 * 1e-9;
        (s(&self.profile_ns), s(&self.runout_ns), s(&self.speed_ns))
    }
}

/// Paths are computed and handed on in chunks of this many, in input
/// order: a run holds one chunk's results at a time, whatever its size.
pub const CHUNK: usize = 256;

/// The profile step: the job's, else 10 m or the DEM cell where larger.
/// A step below a tenth of a cell only interpolates: refused.
pub fn profile_step(job_ds: Option<f64>, cell: f64, warnings: &mut Vec<String>) -> Result<f64, FatalError> {
    match job_ds {
        Some(ds) if ds < 0.1 * cell => Err(fatal(format!(
            "--ds {ds} m is below a tenth of the DEM's {cell:.2} m cells: give at least {:.2} m",
            0.1 * cell
        ))),
        Some(ds) => {
            if ds < cell {
                warnings.push(format!(
                    "--ds {ds} m is finer than the DEM's {cell:.2} m cells: the profile interpolates between cells"
                ));
            }
            Ok(ds)
        }
        None => Ok(10f64.max(cell)),
    }
}

/// The inputs opened: the DEM, the profile step fixed from it, the paths
/// (every feature of the layer) and their split points, the duplicate ids,
/// and what is worth a warning. `runout run` and `runout fit` open them
/// the same way, with the same checks.
pub struct Opened {
    pub dem: DemInfo,
    /// The profile step used (m): fixed here, once.
    pub ds: f64,
    pub features: Vec<VectorFeature>,
    /// Each feature's split points, by its index.
    pub splits: Vec<Vec<Coord<f64>>>,
    /// Later features whose id an earlier one has, with that one's index.
    pub duplicate_of: HashMap<usize, usize>,
    pub warnings: Vec<String>,
}

/// Opens the DEM and reads the paths and split points; `to` says what the
/// paths are for ("run", "fit"). A fatal error is one that stops the
/// command (unreadable DEM or layer, no paths).
pub fn open_inputs(inputs: &Inputs, cache_mb: usize, to: &str) -> Result<Opened, FatalError> {
    // --cache-mb is shared: three quarters GDAL's cache of the file's
    // blocks, a quarter the workers' decoded tiles (each tile held is a
    // tile not decoded again; on the regional bench a run's peak memory
    // grows by what they hold, GDAL's by far less). GDAL reads a number
    // below 100 000 as megabytes.
    let gdal_mb = (cache_mb - cache_mb / 4).max(1);
    gdal::config::set_config_option("GDAL_CACHEMAX", &gdal_mb.to_string())
        .map_err(|e| fatal(format!("cannot set GDAL's cache: {e}")))?;
    let dem =
        DemInfo::open(&inputs.dem, inputs.dem_crs.as_deref())?.with_tile_cache((cache_mb - gdal_mb) << 20);
    let srs = dem.srs();
    let mut layer_report = LayerReport { warnings: dem.warnings.clone() };
    let spec = LayerSpec {
        input: Input::Paths,
        source: &inputs.paths,
        layer: inputs.paths_layer.as_deref(),
        id_field: &inputs.id_field,
        id_field_required: inputs.id_field_given,
        layer_flag: "--paths-layer",
    };
    let features = read_paths(&spec, &srs, &mut layer_report)?;
    if features.is_empty() {
        return Err(bad_input(Input::Paths, &inputs.paths, format!("holds no features: there is no path to {to}")).into());
    }
    let ds = profile_step(inputs.ds_asked, dem.geometry.cell_size(), &mut layer_report.warnings)?;
    let splits = split::read_and_assign(
        inputs.split_points.as_deref(),
        inputs.split_points_layer.as_deref(),
        &features,
        inputs.split_max_dist,
        &srs,
        &mut layer_report,
    )?;
    let duplicate_of = duplicates(&features);
    Ok(Opened { dem, ds, features, splits, duplicate_of, warnings: layer_report.warnings })
}

/// Opens a run's inputs and keeps its shard's paths.
pub fn prepare(job: &Job) -> Result<Prepared, FatalError> {
    let Opened { dem, ds, features, splits, duplicate_of, warnings } = open_inputs(&job.inputs, job.cache_mb, "run")?;
    let layer = crate::app::shard_file::LayerPrint::of(features.iter().map(|f| f.id.as_str()));
    // Duplicates are found over the whole layer; a shard keeps its share.
    let features = match job.shard {
        Some(shard) => features.into_iter().filter(|f| shard.contains(&f.id)).collect(),
        None => features,
    };
    Ok(Prepared { dem, ds, features, splits, duplicate_of, warnings, layer, stages: StageTimes::default() })
}

impl Prepared {
    /// Runs the science on every path, handing the outcomes to `sink` in
    /// input order, `CHUNK` paths at a time; anything wrong with one path
    /// is in its outcome. Returns the seconds spent computing (wall time,
    /// part of it while the sink wrote the chunk before).
    pub fn run(
        &self,
        job: &Job,
        reporter: &Reporter,
        sink: impl FnMut(Vec<PathOutcome>, &Reporter) -> Result<(), FatalError> + Send,
    ) -> Result<f64, FatalError> {
        let work = |f: &VectorFeature, reader: Result<&DemReader, &InputError>| match (
            reader,
            self.duplicate_of.get(&f.index),
        ) {
            (_, Some(&first)) => failed(f, PathError::DuplicateId { id: f.id.clone(), first }),
            (Ok(reader), None) => guarded(f, || process(f, &self.splits[f.index], reader, self.ds, job, &self.stages)),
            (Err(e), None) => failed(f, PathError::Dem(e.to_string())),
        };
        for_each_chunk(&self.features, &self.dem, job.threads, reporter, work, sink)
    }
}

/// Runs one path's work so that a bug in it (a panic) becomes that path's
/// error and never ends the run.
fn guarded(f: &VectorFeature, work: impl FnOnce() -> PathOutcome) -> PathOutcome {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)) {
        Ok(r) => r,
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "a panic".into());
            failed(f, PathError::Internal(what))
        }
    }
}

/// Runs `work` on every path in parallel, each worker with its own DEM
/// handle, each path counted done on `reporter`; results in input order.
pub fn for_each_path<T: Send>(
    features: &[VectorFeature],
    dem: &DemInfo,
    threads: usize,
    reporter: &Reporter,
    work: impl Fn(&VectorFeature, Result<&DemReader, &InputError>) -> T + Sync,
) -> Result<Vec<T>, FatalError> {
    let mut all = Vec::with_capacity(features.len());
    for_each_chunk(features, dem, threads, reporter, work, |chunk, _| {
        all.extend(chunk);
        Ok(())
    })?;
    Ok(all)
}

/// Wall seconds spent in `f`, added to `total`.
fn timed<R>(total: &std::sync::Mutex<f64>, f: impl FnOnce() -> R) -> R {
    let t = std::time::Instant::now();
    let r = f();
    *total.lock().unwrap() += t.elapsed().as_secs_f64();
    r
}

/// As `for_each_path`, handing the results to `sink` `CHUNK` at a time, in
/// input order; the sink runs in the worker pool, so it may use it too.
/// Returns the wall seconds spent computing.
pub fn for_each_chunk<T: Send>(
    features: &[VectorFeature],
    dem: &DemInfo,
    threads: usize,
    reporter: &Reporter,
    work: impl Fn(&VectorFeature, Result<&DemReader, &InputError>) -> T + Sync,
    mut sink: impl FnMut(Vec<T>, &Reporter) -> Result<(), FatalError> + Send,
) -> Result<f64, FatalError> {
    let computing = std::sync::Mutex::new(0.0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| fatal(format!("cannot start {threads} worker threads: {e}")))?;
    // Each chunk is computed while the one before it is written.
    let done = pool.install(|| {
        let compute = |chunk: &[VectorFeature]| -> Vec<T> {
            timed(&computing, || {
                chunk
                    .par_iter()
                    .map_init(
                        || DemReader::open(dem),
                        |reader, f| {
                            let r = work(f, reader.as_ref());
                            reporter.path_done();
                            r
                        },
                    )
                    .collect()
            })
        };
        let mut pending: Option<Vec<T>> = None;
        for chunk in features.chunks(CHUNK) {
            let results = match pending.take() {
                Some(previous) => {
                    let (written, results) = rayon::join(|| sink(previous, reporter), || compute(chunk));
                    written?;
                    results
                }
                None => compute(chunk),
            };
            pending = Some(results);
        }
        pending.map_or(Ok(()), |last| sink(last, reporter))
    });
    reporter.finish_paths();
    done.map(|()| computing.into_inner().unwrap())
}

/// A path brought onto the terrain: its centreline turned to run downhill,
/// and its long profile (MODEL.md section 0).
pub struct OnTerrain {
    pub line: Vec<Coord<f64>>,
    pub reversed: bool,
    pub profile: Profile,
}

/// Why a path could not be brought onto the terrain; the line (oriented)
/// where it got that far.
pub struct TerrainError {
    pub line: Option<(Vec<Coord<f64>>, bool)>,
    pub error: PathError,
}

impl From<PathError> for TerrainError {
    fn from(error: PathError) -> Self {
        TerrainError { line: None, error }
    }
}

/// Bends sharper than this between profile steps make a path that turns
/// back on itself (degrees).
const MAX_BEND_DEG: f64 = 120.0;
/// A path longer than this many times its top-to-end distance winds.
const MAX_WINDING: f64 = 3.0;

/// Checks a line before anything is allocated for its profile: on the
/// DEM, a bounded number of points (its extension included), not winding.
fn check_size(line: &[Coord<f64>], ds: f64, extend_m: f64, dem: &DemInfo) -> Result<(), PathError> {
    let (x0, y0, x1, y1) = dem.extent();
    let mut along = 0.0;
    for (k, p) in line.iter().enumerate() {
        if k > 0 {
            along += (*p - line[k - 1]).x.hypot((*p - line[k - 1]).y);
        }
        if !(p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) {
            return Err(
                ProfileError::Sample { error: crate::science::profile::SampleError::OffTerrain, at: *p, x_m: along }.into()
            );
        }
    }
    let length = crate::science::profile::length(line);
    let points = (length + extend_m) / ds + 2.0;
    if !(points <= MAX_PROFILE_POINTS as f64) {
        return Err(PathError::TooLong { length_m: length, ds, points, max: MAX_PROFILE_POINTS });
    }
    let (first, last) = (line[0], line[line.len() - 1]);
    let straight = (last - first).x.hypot((last - first).y);
    if length > MAX_WINDING * straight {
        return Err(PathError::Winding { length_m: length, straight_m: straight });
    }
    Ok(())
}

/// A bend sharper than `MAX_BEND_DEG` between the steps of these stations;
/// a step of (near) zero length has no direction.
fn check_bends(stations: &[(f64, Coord<f64>)], ds: f64) -> Result<(), PathError> {
    let mut prev: Option<Coord<f64>> = None;
    for w in stations.windows(2) {
        let d = w[1].1 - w[0].1;
        let n = d.x.hypot(d.y);
        if n < 1e-6 * ds {
            continue;
        }
        let d = d / n;
        if let Some(p) = prev {
            let angle = (p.x * d.x + p.y * d.y).clamp(-1.0, 1.0).acos().to_degrees();
            if angle > MAX_BEND_DEG {
                return Err(PathError::TurnsBack { x_m: w[0].0, angle_deg: angle });
            }
        }
        prev = Some(d);
    }
    Ok(())
}

/// The points a profile reads the DEM at, for either orientation of the
/// line (`forward` holds its stations as drawn), with the stations of its
/// straight extension beyond either end.
fn needed_points(line: &[Coord<f64>], forward: &[(f64, Coord<f64>)], ds: f64, extend_m: f64) -> Vec<Coord<f64>> {
    let mut reversed = line.to_vec();
    reversed.reverse();
    let mut pts: Vec<Coord<f64>> = forward.iter().map(|s| s.1).collect();
    pts.extend(stations(&reversed, ds).into_iter().map(|s| s.1));
    if extend_m > 0.0 {
        for l in [line, &reversed[..]] {
            pts.extend(crate::science::profile::extension_stations(l, ds, extend_m).into_iter().map(|s| s.1));
        }
    }
    pts
}

pub fn on_terrain(f: &VectorFeature, reader: &DemReader, ds: f64, extend_m: f64) -> Result<OnTerrain, TerrainError> {
    let mut line = f.coords.clone().map_err(PathError::from)?;
    line.dedup();
    if line.len() < 2 {
        return Err(PathError::TooFewVertices.into());
    }
    check_size(&line, ds, extend_m, reader.info())?;
    let forward = stations(&line, ds);
    check_bends(&forward, ds)?;
    let grid = reader.grid_for(needed_points(&line, &forward, ds, extend_m)).map_err(PathError::Dem)?;
    let length = crate::science::profile::length(&line);
    let z_end = |at: Coord<f64>, x_m: f64| {
        grid.elevation(at).map_err(|error| PathError::from(ProfileError::Sample { error, at, x_m }))
    };
    let (z_first, z_last) = (z_end(line[0], 0.0)?, z_end(*line.last().unwrap(), length)?);
    let reversed = z_first < z_last;
    if reversed {
        line.reverse();
    }
    let profile = if extend_m > 0.0 {
        Profile::extract_extended(&line, ds, &grid, extend_m)
    } else {
        Profile::extract(&line, ds, &grid)
    };
    match profile {
        Ok(profile) => Ok(OnTerrain { line, reversed, profile }),
        Err(e) => Err(TerrainError { line: Some((line, reversed)), error: e.into() }),
    }
}

/// Later features whose id an earlier one already has, with that one's index.
fn duplicates(features: &[VectorFeature]) -> HashMap<usize, usize> {
    let mut first: HashMap<&str, usize> = HashMap::new();
    let mut dup = HashMap::new();
    for f in features {
        match first.get(f.id.as_str()) {
            Some(&i) => {
                dup.insert(f.index, i);
            }
            None => {
                first.insert(&f.id, f.index);
            }
        }
    }
    dup
}

/// Nodata under a path where no tile of a mosaic lies is a missing tile.
fn in_a_gap(error: PathError, dem: &DemInfo) -> PathError {
    match (&error, &dem.tiles) {
        (PathError::Profile(ProfileError::Sample { error: SampleError::NoData, at, x_m }), Some(tiles))
            if !tiles.covers(*at) =>
        {
            PathError::MissingTile { tiles: tiles.source.clone(), x: at.x, y: at.y, x_m: *x_m }
        }
        _ => error,
    }
}

fn process(
    f: &VectorFeature,
    split_points: &[Coord<f64>],
    reader: &DemReader,
    ds: f64,
    job: &Job,
    stages: &StageTimes,
) -> PathOutcome {
    let attributes = match &f.attributes {
        Ok(a) => *a,
        Err(e) => return failed(f, e.clone().into()),
    };
    let started = std::time::Instant::now();
    let on = on_terrain(f, reader, ds, job.extend_runout);
    StageTimes::add(&stages.profile_ns, started);
    let OnTerrain { line, reversed, profile } = match on {
        Ok(t) => t,
        Err(TerrainError { line, error }) => {
            let mut r = failed(f, in_a_gap(error, reader.info()));
            if let Some((line, reversed)) = line {
                r.line = Some(line);
                r.reversed = reversed;
            }
            return r;
        }
    };
    let split_x = split_points.iter().map(|p| project_onto(&line, *p).0).max_by(f64::total_cmp);
    let overrides = PathOverrides { mu0: attributes.mu0, n: attributes.n };
    let started = std::time::Instant::now();
    let placement = place(&profile, split_x, &job.science, overrides).map_err(PathError::from);
    StageTimes::add(&stages.runout_ns, started);
    let started = std::time::Instant::now();
    let analysis = placement.map(|p| with_speeds(&profile, p, &job.science));
    StageTimes::add(&stages.speed_ns, started);
    PathOutcome {
        index: f.index,
        id: f.id.clone(),
        name: f.name.clone(),
        attributes,
        reversed,
        line: Some(line),
        profile: Some(profile),
        split_x,
        analysis,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outcome::PathAttributes;

    #[test]
    fn a_panic_in_one_path_becomes_its_internal_error() {
        let f = VectorFeature {
            index: 3,
            id: "p3".into(),
            id_from_field: true,
            name: String::new(),
            attributes: Ok(PathAttributes::default()),
            coords: Ok(vec![]),
        };
        let r = guarded(&f, || panic!("index out of bounds"));
        assert_eq!(r.index, 3);
        let e = r.analysis.unwrap_err();
        assert_eq!(e, PathError::Internal("index out of bounds".into()));
        assert!(e.to_string().starts_with("internal error: index out of bounds; please report it"));
    }
}
