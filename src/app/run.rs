//! `runout run`: a job's paths through the science, into one output folder.

use crate::app::error::{fatal, FatalError};
use crate::app::progress::Reporter;
use crate::app::run_output::{scenario_names, settings_json, RunOutput};
use crate::app::{job::Job, settings::Settings};
use crate::io::output::error::{OutputError, WriteError};
use crate::io::output::folder::{Manifest, RunFolder};
use crate::io::shard_file::{OutcomeWriter, OUTCOMES};
use std::path::{Path, PathBuf};

/// The sample job shipped in samples/, found from where runout runs (the
/// source folder of a checkout, where README's quick start runs it).
fn sample_job() -> Result<PathBuf, FatalError> {
    let sample = Path::new("samples/avakot/runout.toml");
    if sample.exists() {
        Ok(sample.to_path_buf())
    } else {
        Err(fatal(format!(
            "no job given, and the sample job {} is not in this folder: give a JOB file, or --dem and --paths (runout run --help)",
            sample.display()
        )))
    }
}

/// Runs a job: the job file's settings under the flags'. Returns the exit
/// code (`exit::COMPLETE` or `exit::PARTIAL`).
pub fn run(job_file: Option<PathBuf>, flags: Settings, reporter: &Reporter) -> Result<u8, FatalError> {
    let job_file = match job_file {
        Some(j) => Some(j),
        None if !flags.has_inputs() => {
            let sample = sample_job()?;
            reporter.say("note", &format!("no job given: running the sample job {}", sample.display()));
            Some(sample)
        }
        None => None,
    };
    let settings = match &job_file {
        Some(path) => flags.over(Settings::from_job_file(path)?),
        None => flags,
    };
    let job = Job::from_settings(settings.clone())?;
    for note in &job.notes {
        reporter.say("warning", note);
    }
    // The lock first, so that a second run into the same folder stops at once.
    let folder = RunFolder::begin(&job.inputs.out, "run")?;
    let started = std::time::Instant::now();
    let fingerprint = job.shard.is_some();
    let (job, prepared) = crate::app::engine::prepare(job, fingerprint)?;
    let read = started.elapsed().as_secs_f64();
    reporter.start("run", prepared.features.len(), &scenario_names(&job), &job.inputs.out);
    let mut output = RunOutput::create(&job, &prepared, &folder, reporter)?;
    // A shard also keeps its paths' outcomes, for `runout merge`.
    let shard_file = |e: WriteError| FatalError::Output(OutputError::write(folder.out().join(OUTCOMES), e));
    let mut outcomes = match job.shard {
        Some(_) => Some(OutcomeWriter::create(folder.path()).map_err(shard_file)?),
        None => None,
    };
    let computing = prepared.run(&job, reporter, |chunk, messages| {
        if let Some(o) = &mut outcomes {
            o.append(&chunk).map_err(shard_file)?;
        }
        output.write_chunk(chunk, messages)
    })?;
    if let Some(w) = prepared.dem.artefact_warning() {
        reporter.say("warning", &w);
    }
    if let (Some(o), Some(shard), Some(layer)) = (outcomes, job.shard, prepared.layer) {
        o.finish(shard, layer, settings_json(&settings), prepared.dem.block_sums()).map_err(shard_file)?;
    }
    let mut inputs = job.inputs.files();
    inputs.extend(job_file.map(|p| p.display().to_string()));
    let done = output.finish(folder, Manifest::new(settings_json(&settings), inputs, 0))?;
    reporter.end(done.code, done.tally_json(), &job.inputs.out);
    let total = started.elapsed().as_secs_f64();
    let (profiles, runouts, speeds) = prepared.stages.seconds();
    println!(
        "{}; wrote {} in {total:.2} s (reading {read:.2} s; computing {computing:.2} s, of thread time {profiles:.2} s on profiles, {runouts:.2} s on beta points and run-outs, {speeds:.2} s on speeds and zones; writing {:.2} s beside it)",
        done.counts,
        job.inputs.out.display(),
        done.writing,
    );
    Ok(done.code)
}
