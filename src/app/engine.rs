//! The run: inputs in, every path through profile, beta point and run-out
//! model in parallel, results in input order.

use crate::app::error::{fatal, FatalError};
use crate::app::inputs::Inputs;
use crate::app::job::Job;
use crate::app::progress::Reporter;
use crate::app::terrain::{on_terrain, OnTerrain, TerrainError};
use crate::io::clock::Stamp;
use crate::io::input::beta_lines::{self, PathBetaLine};
use crate::io::input::dem::{DemInfo, DemReader};
use crate::io::input::paths::{read_paths, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::split::{self, PathSplits};
use crate::io::input::{bad_input, Input, InputError};
use crate::outcome::{PathError, PathOutcome};
use crate::science::analysis::{place, with_speeds, PathOverrides};
use crate::science::profile::{project_onto, ProfileError, SampleError};
use geo::Coord;
use rayon::prelude::*;
use std::collections::HashMap;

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
        range: None,
        range_model: None,
        analysis: Err(error),
    }
}

/// What a run found before its paths: its inputs opened (the DEM, the
/// profile step, this run's paths and what was given with them), and what
/// the plan adds to them.
pub struct Prepared {
    /// As `open_inputs` opened them, the paths kept to a shard's share;
    /// the beta lines as drawn are in `given`.
    pub inputs: Opened,
    /// The fingerprint of the inputs (the whole layer, every shard's),
    /// where it was asked for: for `runout merge`.
    pub layer: Option<crate::io::shard_file::LayerPrint>,
    /// Time spent in each stage of the science, summed over the threads.
    pub stages: StageTimes,
    /// The ranges of a run with a range per region or per path.
    pub ranges: Option<crate::app::ranges::Ranges>,
    /// Each path's range for either end as its top (`Ranges::plan`), by
    /// feature index; empty without `ranges`.
    pub path_ranges: HashMap<usize, crate::app::ranges::PathRange>,
    /// The split points, beta lines and range regions given, for the map.
    pub given: GivenInputs,
}

pub use crate::io::output::layers::GivenInputs;

/// Seconds spent bringing paths onto the terrain (DEM reads and profiles),
/// finding beta points and run-outs, and on speeds and zones, summed over
/// the worker threads: their CPU time where the system tells it
/// (`clock::Stamp`), so that a thread waiting for a core adds nothing.
#[derive(Debug, Default)]
pub struct StageTimes {
    profile_ns: std::sync::atomic::AtomicU64,
    runout_ns: std::sync::atomic::AtomicU64,
    speed_ns: std::sync::atomic::AtomicU64,
}

impl StageTimes {
    fn add(counter: &std::sync::atomic::AtomicU64, since: Stamp) {
        counter.fetch_add((since.elapsed() * 1e9) as u64, std::sync::atomic::Ordering::Relaxed);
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
/// Most vertices of paths in one chunk.
pub const CHUNK_VERTICES: usize = 100_000;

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
        None => Ok(crate::app::defaults::PROFILE_STEP_M.max(cell)),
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
    pub splits: Vec<PathSplits>,
    /// Where each feature's beta line crosses it, by its index.
    pub beta_lines: Vec<PathBetaLine>,
    /// The beta lines as drawn, for the map.
    pub beta_line_shapes: Vec<crate::io::input::beta_lines::DrawnBetaLine>,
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
    // grows by what they hold, GDAL's by far less).
    let gdal_mb = (cache_mb - cache_mb / 4).max(1);
    crate::io::gdal_env::set_block_cache_mb(gdal_mb).map_err(fatal)?;
    let dem = DemInfo::open(&inputs.dem, inputs.dem_crs.as_deref())?.with_tile_cache((cache_mb - gdal_mb) << 20);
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
        return Err(
            bad_input(Input::Paths, &inputs.paths, format!("holds no features: there is no path to {to}")).into()
        );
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
    let (beta_lines, beta_line_shapes) = beta_lines::read_and_assign(
        inputs.beta_lines.as_deref(),
        inputs.beta_lines_layer.as_deref(),
        &features,
        &srs,
        &mut layer_report,
    )?;
    let duplicate_of = duplicates(&features);
    Ok(Opened {
        dem,
        ds,
        features,
        splits,
        beta_lines,
        beta_line_shapes,
        duplicate_of,
        warnings: layer_report.warnings,
    })
}

/// Opens a run's inputs and keeps its shard's paths; `fingerprint`: the
/// inputs' fingerprint is wanted (a shard keeps it, merge checks it).
/// Returns the finished plan with them: the job with what its ranges add
/// to the outputs (a range per region or per path may bring a band and its
/// words), so that no caller patches it afterwards, and the inputs opened
/// (the profile step fixed from the DEM, each path's range resolved).
pub fn prepare(job: Job, fingerprint: bool) -> Result<(Job, Prepared), FatalError> {
    let mut inputs = open_inputs(&job.inputs, job.cache_mb, "run")?;
    // A shard keeps, and a merge checks, the sums of the DEM's blocks read.
    if fingerprint {
        inputs.dem = inputs.dem.with_block_sums();
    }
    let ranges = crate::app::ranges::Ranges::read(&job, &inputs.features, &inputs.dem)?;
    let layer = match fingerprint {
        true => Some(crate::io::shard_file::LayerPrint::of(
            &inputs.features,
            &inputs.splits,
            &inputs.beta_lines,
            ranges.as_ref().and_then(|r| r.areas()),
            &inputs.dem,
            inputs.dem.cells_hash()?,
        )),
        false => None,
    };
    // What the expert drew, for the map: over the whole layer, as the merge
    // of the shards has it.
    let given = GivenInputs {
        split_points: inputs
            .features
            .iter()
            .zip(&inputs.splits)
            .flat_map(|(f, s)| s.iter().flatten().map(move |c| (f.id.clone(), *c)))
            .collect(),
        beta_lines: std::mem::take(&mut inputs.beta_line_shapes),
        regions: ranges.as_ref().and_then(|r| r.areas()).map_or_else(Vec::new, |a| {
            a.areas
                .iter()
                .map(|area| {
                    let rings = area
                        .shape
                        .0
                        .iter()
                        .map(|p| {
                            std::iter::once(p.exterior())
                                .chain(p.interiors())
                                .map(|r| r.0.clone())
                                .collect::<Vec<Vec<geo::Coord<f64>>>>()
                        })
                        .collect();
                    crate::io::output::layers::GivenRegion { id: area.id.clone(), range: area.range.clone(), rings }
                })
                .collect()
        }),
    };
    // Duplicates are found over the whole layer; a shard keeps its share.
    if let Some(shard) = job.shard {
        inputs.features.retain(|f| shard.contains(&f.id));
    }
    let path_ranges = ranges.as_ref().map_or_else(HashMap::new, |r| r.plan(&inputs.features));
    let job = job.with_ranges(ranges.as_ref());
    let prepared = Prepared { inputs, layer, stages: StageTimes::default(), ranges, path_ranges, given };
    Ok((job, prepared))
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
            self.inputs.duplicate_of.get(&f.index),
        ) {
            (_, Some(&first)) => failed(f, PathError::DuplicateId { id: f.id.clone(), first }),
            (Ok(reader), None) => guarded(f, || {
                let given = (&self.inputs.splits[f.index], &self.inputs.beta_lines[f.index]);
                let ranges = self.ranges.as_ref().map(|r| (r, self.path_ranges.get(&f.index)));
                process(f, given, reader, self.inputs.ds, (job, ranges), &self.stages)
            }),
            (Err(e), None) => failed(f, PathError::Dem(e.to_string())),
        };
        // A DEM that fails part-way (a file cut short or changing, a
        // transfer broken off) cannot serve the run: it stops, before the
        // chunk is written, and the previous run is kept.
        let mut sink = sink;
        let checked = |chunk: Vec<PathOutcome>, reporter: &Reporter| {
            // The first with GDAL's reason, where one has it (a second
            // read of a broken block may fail without one).
            let broken: Vec<(String, String)> = chunk
                .iter()
                .filter_map(|o| match &o.analysis {
                    Err(PathError::Dem(why)) => Some((o.label(), why.clone())),
                    _ => None,
                })
                .collect();
            let given = |(_, why): &&(String, String)| !why.contains(crate::io::words::NO_REASON);
            let broken = broken.iter().find(given).or(broken.first()).cloned();
            if let Some((path, why)) = broken {
                return Err(FatalError::Input(crate::io::input::bad_input(
                    crate::io::input::Input::Dem,
                    &self.inputs.dem.path,
                    format!("failed part-way through the run, on {path}: {why}; the file may be cut short or changing, or its server broke off the transfer: check it (gdalinfo -checksum) and run again"),
                )));
            }
            sink(chunk, reporter)
        };
        for_each_chunk(&self.inputs.features, &self.inputs.dem, job.threads, reporter, work, checked)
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

/// The pool of `threads` workers (0: one per core) a run or a merge
/// computes in; the one place that starts them, and says why it could not.
pub fn worker_pool(threads: usize) -> Result<rayon::ThreadPool, FatalError> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| {
        fatal(format!(
            "cannot start {} worker threads: {e}; give fewer with --threads",
            crate::app::checks::busy_threads(threads)
        ))
    })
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
    let pool = worker_pool(threads)?;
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
        for chunk in chunks(features) {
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

/// The features in chunks of at most `CHUNK` paths and at most
/// `CHUNK_VERTICES` vertices (at least one path each): a chunk's outcomes
/// and tables hold each vertex a few times over while it is written, so
/// that memory follows the vertices in flight, not the layer's.
pub fn chunks(features: &[VectorFeature]) -> Vec<&[VectorFeature]> {
    let mut out = Vec::new();
    let (mut start, mut vertices) = (0, 0);
    for (i, f) in features.iter().enumerate() {
        let n = f.coords.as_ref().map_or(0, Vec::len);
        if i > start && (i - start == CHUNK || vertices + n > CHUNK_VERTICES) {
            out.push(&features[start..i]);
            (start, vertices) = (i, 0);
        }
        vertices += n;
    }
    if start < features.len() {
        out.push(&features[start..]);
    }
    out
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
            PathError::MissingTile {
                tiles: tiles.source.clone(),
                x: at.x,
                y: at.y,
                along: format!("{x_m:.0} m along the path"),
            }
        }
        (PathError::EndInHole { end, x, y }, Some(tiles)) if !tiles.covers(Coord { x: *x, y: *y }) => {
            PathError::MissingTile {
                tiles: tiles.source.clone(),
                x: *x,
                y: *y,
                along: format!("the path's {end} vertex as drawn"),
            }
        }
        _ => error,
    }
}

/// Where a path's beta point is given (the crossing of its beta line, or
/// its `beta_x_m`), before the line is turned downhill; an error where
/// both give it, or its beta line cannot be used.
pub enum GivenBeta {
    Rule,
    Crossing(Coord<f64>),
    Distance(f64),
}

impl GivenBeta {
    pub fn of(line: &PathBetaLine, attribute: Option<f64>) -> Result<GivenBeta, PathError> {
        match (line, attribute) {
            (Err(e), _) => Err(e.clone().into()),
            (Ok(Some((line, _))), Some(_)) => {
                Err(crate::outcome::BetaLineError::LineAndAttribute { line: line.clone() }.into())
            }
            (Ok(Some((_, at))), None) => Ok(GivenBeta::Crossing(*at)),
            (Ok(None), Some(x)) => Ok(GivenBeta::Distance(x)),
            (Ok(None), None) => Ok(GivenBeta::Rule),
        }
    }

    /// The given beta point's horizontal distance from the top of `line`
    /// (drawn top first), if any.
    pub fn x_on(&self, line: &[Coord<f64>]) -> Option<f64> {
        match self {
            GivenBeta::Rule => None,
            GivenBeta::Crossing(at) => Some(project_onto(line, *at).0),
            GivenBeta::Distance(x) => Some(*x),
        }
    }
}

/// A path's split points, or the error of two that claim it.
pub fn split_points(splits: &PathSplits) -> Result<&[Coord<f64>], PathError> {
    splits.as_deref().map_err(|t| PathError::SplitTwice {
        first: t.first.0.clone(),
        first_x: t.first.1.x,
        first_y: t.first.1.y,
        second: t.second.0.clone(),
        second_x: t.second.1.x,
        second_y: t.second.1.y,
    })
}

fn process(
    f: &VectorFeature,
    (splits, beta_line): (&PathSplits, &PathBetaLine),
    reader: &DemReader,
    ds: f64,
    (job, ranges): (&Job, Option<(&crate::app::ranges::Ranges, Option<&crate::app::ranges::PathRange>)>),
    stages: &StageTimes,
) -> PathOutcome {
    let attributes = match &f.attributes {
        Ok(a) => *a,
        Err(e) => return failed(f, e.clone().into()),
    };
    let split_points = match split_points(splits) {
        Ok(p) => p,
        Err(e) => return failed(f, e),
    };
    let given = match GivenBeta::of(beta_line, attributes.beta_x) {
        Ok(g) => g,
        Err(e) => return failed(f, e),
    };
    let started = Stamp::now();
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
    let chosen = match ranges {
        None => Ok(job.own_range()),
        Some((r, planned)) => planned
            .ok_or_else(|| PathError::Internal("no range was planned for the path".into()))
            .and_then(|p| p.with_top(reversed).clone())
            .and_then(|choice| r.resolve(job, &choice)),
    };
    let (range, science, range_model) = match chosen {
        Ok(c) => c,
        Err(e) => {
            let mut r = failed(f, e);
            (r.line, r.reversed, r.profile) = (Some(line), reversed, Some(profile));
            return r;
        }
    };
    let split_x = split_points.iter().map(|p| project_onto(&line, *p).0).max_by(f64::total_cmp);
    let overrides = PathOverrides { mu0: attributes.mu0, n: attributes.n, beta_x: given.x_on(&line) };
    let started = Stamp::now();
    let placement = place(&profile, split_x, science, overrides).map_err(PathError::from);
    StageTimes::add(&stages.runout_ns, started);
    let started = Stamp::now();
    let analysis = placement.map(|p| with_speeds(&profile, p, science));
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
        range: Some(range),
        range_model: Some(range_model.to_string()),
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
            range: None,
        };
        let r = guarded(&f, || panic!("index out of bounds"));
        assert_eq!(r.index, 3);
        let e = r.analysis.unwrap_err();
        assert_eq!(e, PathError::Internal("index out of bounds".into()));
        assert!(e.to_string().starts_with("internal error: index out of bounds; please report it"));
    }
}
