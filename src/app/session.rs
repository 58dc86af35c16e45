//! One run of a job into one output folder: the sequence `runout run` and
//! `runout merge` share. The folder is locked first (a second run into it
//! stops at once), then the inputs are opened and the plan finished
//! (`engine::prepare`: the profile step and each path's range fixed before
//! any path runs); then the outputs are opened, every path's outcome is
//! written in input order, and the folder is put in place whole with its
//! manifest. The outcomes come from one of two sources: the science
//! ([`Source::Compute`]), or the shards of a run read back
//! ([`Source::Replay`]).

use crate::app::engine::{self, Prepared};
use crate::app::error::FatalError;
use crate::app::job::Job;
use crate::app::progress::Reporter;
use crate::app::run_output::{scenario_names, Done, RunOutput};
use crate::io::output::error::{OutputError, WriteError};
use crate::io::output::folder::{Manifest, RunFolder};
use crate::io::shard_file::{OutcomeWriter, Shards, OUTCOMES};
use std::time::Instant;

/// A job with its output folder locked and its inputs opened.
pub struct Session {
    /// The finished plan: nothing changes it once the session has begun.
    pub job: Job,
    pub prepared: Prepared,
    folder: RunFolder,
    started: Instant,
}

/// Where a session's outcomes come from.
pub enum Source<'a> {
    /// The science, path by path (`runout run`). A shard's session also
    /// keeps its outcomes for the merge, with the run's settings.
    Compute,
    /// The outcomes of the shards of one run, read back in input order
    /// (`runout merge`): the science is not run again.
    Replay(&'a mut Shards),
}

/// What a finished session tells its caller.
pub struct Finished {
    pub done: Done,
    /// Seconds from the folder's lock to the inputs opened.
    pub reading: f64,
    /// Seconds computing (wall time; in part while the writers wrote).
    pub computing: f64,
    /// Seconds from the folder's lock to the folder in place.
    pub total: f64,
    /// Thread seconds on profiles, on beta points and run-outs, and on
    /// speeds and zones (`engine::StageTimes`; none in a replay).
    pub stages: (f64, f64, f64),
}

impl Session {
    /// Locks the job's output folder, opens its inputs and finishes its
    /// plan; `fingerprint`: the inputs' fingerprint is wanted (a shard
    /// keeps it, a merge checks it).
    pub fn begin(job: Job, fingerprint: bool) -> Result<Session, FatalError> {
        // The lock first, so that a second run into the same folder stops at once.
        let folder = RunFolder::begin(&job.inputs.out, "run")?;
        let started = Instant::now();
        let (job, prepared) = engine::prepare(job, fingerprint)?;
        Ok(Session { job, prepared, folder, started })
    }

    /// Writes every path's outcome from `source` into the folder and puts
    /// it in place, its manifest with `settings` (the run's, as given) and
    /// `inputs` (the files read beside the job's own inputs); `command`
    /// names the run in `--progress json`'s start event.
    pub fn write(
        self,
        command: &str,
        source: Source,
        settings: serde_json::Value,
        inputs: Vec<String>,
        reporter: &Reporter,
    ) -> Result<Finished, FatalError> {
        let Session { job, prepared, folder, started } = self;
        let reading = started.elapsed().as_secs_f64();
        reporter.start(command, prepared.inputs.features.len(), &scenario_names(&job), &job.inputs.out);
        let mut output = RunOutput::create(&job, &prepared, &folder, reporter)?;
        let computing = match source {
            Source::Compute => compute(&job, &prepared, &folder, &mut output, &settings, reporter)?,
            Source::Replay(shards) => replay(&job, &prepared, &mut output, shards, reporter)?,
        };
        let mut files = job.inputs.files();
        files.extend(inputs);
        let done = output.finish(folder, Manifest::new(settings, files, 0))?;
        reporter.end(done.code, done.tally_json(), &job.inputs.out);
        let (total, stages) = (started.elapsed().as_secs_f64(), prepared.stages.seconds());
        Ok(Finished { done, reading, computing, total, stages })
    }
}

/// The science on every path, each chunk written as it comes; a shard also
/// keeps the outcomes, for `runout merge`.
fn compute(
    job: &Job,
    prepared: &Prepared,
    folder: &RunFolder,
    output: &mut RunOutput,
    settings: &serde_json::Value,
    reporter: &Reporter,
) -> Result<f64, FatalError> {
    let shard_file = |e: WriteError| FatalError::Output(OutputError::write(folder.out().join(OUTCOMES), e));
    let mut outcomes = match job.shard {
        Some(_) => Some(OutcomeWriter::create(folder.path()).map_err(shard_file)?),
        None => None,
    };
    let computing = prepared.run(job, reporter, |chunk, messages| {
        if let Some(o) = &mut outcomes {
            o.append(&chunk).map_err(shard_file)?;
        }
        output.write_chunk(chunk, messages)
    })?;
    if let Some(w) = prepared.inputs.dem.artefact_warning() {
        reporter.say("warning", &w);
    }
    if let (Some(o), Some(shard), Some(layer)) = (outcomes, job.shard, prepared.layer) {
        o.finish(shard, layer, settings.clone(), prepared.inputs.dem.block_sums()).map_err(shard_file)?;
    }
    Ok(computing)
}

/// The shards' outcomes, in the same chunks a single run writes, each
/// checked to be the path the inputs hold there.
fn replay(
    job: &Job,
    prepared: &Prepared,
    output: &mut RunOutput,
    shards: &mut Shards,
    reporter: &Reporter,
) -> Result<f64, FatalError> {
    let started = Instant::now();
    let pool = engine::worker_pool(job.threads)?;
    pool.install(|| -> Result<(), FatalError> {
        for chunk in engine::chunks(&prepared.inputs.features) {
            let mut outcomes = Vec::with_capacity(chunk.len());
            for f in chunk {
                match shards.next_outcome()? {
                    Some(r) if r.index == f.index && r.id == f.id => outcomes.push(r),
                    found => {
                        return Err(FatalError::Shard(format!(
                            "the shards lack {} (feature {}){}: run every shard of the job again",
                            crate::outcome::label(&f.id, &f.name),
                            f.index,
                            found.map_or(String::new(), |r| format!(", and give {} in its place", r.label()))
                        )))
                    }
                }
            }
            output.write_chunk(outcomes, reporter)?;
            reporter.paths_done(chunk.len());
        }
        reporter.finish_paths();
        Ok(())
    })?;
    if let Some(extra) = shards.next_outcome()? {
        return Err(FatalError::Shard(format!(
            "the shards hold {} beyond the paths of {}: run every shard of the job again",
            extra.label(),
            job.inputs.paths
        )));
    }
    Ok(started.elapsed().as_secs_f64())
}
