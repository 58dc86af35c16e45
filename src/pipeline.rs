//! The run: inputs in, every path through profile, beta point and run-out
//! model in parallel, results in input order.

use crate::analysis::{analyse, Analysis, PathOverrides};
use crate::input::dem::{DemInfo, DemReader};
use crate::input::paths::{read_paths, LayerReport, VectorFeature};
use crate::input::{split, FatalError};
use crate::job::Job;
use crate::profile::{project_onto, stations, Elevation, Profile, ProfileError};
use geo::Coord;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::HashMap;

/// One path's outcome. `errors` empty means every step and level succeeded.
#[derive(Debug, Clone)]
pub struct PathResult {
    pub index: usize,
    pub id: String,
    pub name: String,
    pub attributes: crate::input::paths::PathAttributes,
    /// The path was drawn uphill and has been turned round.
    pub reversed: bool,
    /// The centreline in the DEM's CRS, top first.
    pub line: Option<Vec<Coord<f64>>>,
    pub profile: Option<Profile>,
    /// Horizontal distance of the (lowest) split point from the top.
    pub split_x: Option<f64>,
    pub analysis: Option<Analysis>,
    pub errors: Vec<String>,
}

impl PathResult {
    fn failed(f: &VectorFeature, error: String) -> PathResult {
        PathResult {
            index: f.index,
            id: f.id.clone(),
            name: f.name.clone(),
            attributes: f.attributes,
            reversed: false,
            line: None,
            profile: None,
            split_x: None,
            analysis: None,
            errors: vec![error],
        }
    }

    /// "ok", or the errors met, for paths.csv.
    pub fn status(&self) -> String {
        if self.errors.is_empty() {
            "ok".into()
        } else {
            self.errors.join("; ")
        }
    }

    /// "path 3 (Gar23)" for messages.
    pub fn label(&self) -> String {
        crate::input::paths::label(&self.id, &self.name)
    }
}

pub struct RunReport {
    pub dem: DemInfo,
    /// The profile step used (m).
    pub ds: f64,
    pub results: Vec<PathResult>,
    pub warnings: Vec<String>,
}

impl RunReport {
    pub fn failed_paths(&self) -> usize {
        self.results.iter().filter(|r| !r.errors.is_empty()).count()
    }
}

/// Runs the science on every path. A fatal error is one that stops the run
/// (unreadable DEM or layer); anything wrong with one path is in its result.
pub fn compute(job: &Job, progress: bool) -> Result<RunReport, FatalError> {
    let dem = DemInfo::open(&job.dem, job.dem_crs.as_deref())?;
    let srs = dem.srs();
    let mut layer_report = LayerReport { warnings: dem.warnings.clone() };
    let features = read_paths(&job.paths, &job.id_field, &srs, &mut layer_report)?;
    let cell = dem.geometry.cell_size();
    let ds = match job.ds {
        Some(ds) => {
            if ds < cell {
                layer_report.warnings.push(format!(
                    "--ds {ds} m is finer than the DEM's {cell:.2} m cells: the profile interpolates between cells"
                ));
            }
            ds
        }
        None => 10f64.max(cell),
    };
    let splits =
        split::read_and_assign(job.split_points.as_deref(), &features, job.split_max_dist, &srs, &mut layer_report)?;
    let duplicate_of = duplicates(&features);

    let work = |f: &VectorFeature, reader: Result<&DemReader, &FatalError>| match (reader, duplicate_of.get(&f.index)) {
        (_, Some(first)) => PathResult::failed(
            f,
            format!("duplicate path id {} (feature {first} has it too): give every path its own id", f.id),
        ),
        (Ok(reader), None) => process(f, &splits[f.index], reader, ds, job),
        (Err(e), None) => PathResult::failed(f, e.to_string()),
    };
    let results = for_each_path(&features, &dem, job.threads, progress, work)?;
    Ok(RunReport { dem, ds, results, warnings: layer_report.warnings })
}

/// Runs `work` on every path in parallel, each worker with its own DEM
/// handle, with a progress bar when asked; results in input order.
pub fn for_each_path<T: Send>(
    features: &[VectorFeature],
    dem: &DemInfo,
    threads: usize,
    progress: bool,
    work: impl Fn(&VectorFeature, Result<&DemReader, &FatalError>) -> T + Sync,
) -> Result<Vec<T>, FatalError> {
    let bar = if progress { ProgressBar::new(features.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} paths  {elapsed} (eta {eta})").unwrap());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| crate::input::fatal(format!("cannot start {threads} worker threads: {e}")))?;
    let results = pool.install(|| {
        features
            .par_iter()
            .map_init(
                || DemReader::open(dem),
                |reader, f| {
                    let r = work(f, reader.as_ref());
                    bar.inc(1);
                    r
                },
            )
            .collect()
    });
    bar.finish_and_clear();
    Ok(results)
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
    pub message: String,
}

pub fn on_terrain(f: &VectorFeature, reader: &DemReader, ds: f64) -> Result<OnTerrain, TerrainError> {
    let fail = |message: String| TerrainError { line: None, message };
    let mut line = f.coords.clone().map_err(fail)?;
    line.dedup();
    if line.len() < 2 {
        return Err(fail("line has fewer than two distinct vertices".into()));
    }
    let mut reversed_line = line.clone();
    reversed_line.reverse();
    let needed = stations(&line, ds).into_iter().chain(stations(&reversed_line, ds)).map(|s| s.1);
    let grid = reader.grid_for(needed).map_err(fail)?;
    let length = crate::profile::length(&line);
    let z_end = |at: Coord<f64>, x_m: f64| {
        grid.elevation(at).map_err(|error| fail(ProfileError::Sample { error, at, x_m }.to_string()))
    };
    let (z_first, z_last) = (z_end(line[0], 0.0)?, z_end(*line.last().unwrap(), length)?);
    let reversed = z_first < z_last;
    if reversed {
        line = reversed_line;
    }
    match Profile::extract(&line, ds, &grid) {
        Ok(profile) => Ok(OnTerrain { line, reversed, profile }),
        Err(e) => Err(TerrainError { line: Some((line, reversed)), message: e.to_string() }),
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

fn process(f: &VectorFeature, split_points: &[Coord<f64>], reader: &DemReader, ds: f64, job: &Job) -> PathResult {
    let OnTerrain { line, reversed, profile } = match on_terrain(f, reader, ds) {
        Ok(t) => t,
        Err(TerrainError { line, message }) => {
            let mut r = PathResult::failed(f, message);
            if let Some((line, reversed)) = line {
                r.line = Some(line);
                r.reversed = reversed;
            }
            return r;
        }
    };
    let mut result =
        PathResult { reversed, line: Some(line.clone()), errors: Vec::new(), ..PathResult::failed(f, String::new()) };
    result.split_x = split_points.iter().map(|p| project_onto(&line, *p).0).max_by(f64::total_cmp);
    let overrides = PathOverrides { mu0: f.attributes.mu0, n: f.attributes.n };
    if let Some(n) = overrides.n.filter(|n| !(0.0..=1.0).contains(n)) {
        result.errors.push(format!("attribute n = {n} must lie between 0 and 1 (McClung 1990, eq. 16)"));
        return result;
    }
    match analyse(&profile, result.split_x, &job.beta, &job.model, &job.speed, overrides) {
        Ok(a) => {
            result.errors.extend(a.failures.iter().map(|e| e.to_string()));
            for (r, sp) in a.runouts.iter().zip(&a.speeds) {
                if let Err(e) = sp {
                    result.errors.push(format!("{}: {e}", r.level));
                }
            }
            result.analysis = Some(a);
        }
        Err(e) => result.errors.push(e.to_string()),
    }
    result.profile = Some(profile);
    result
}
