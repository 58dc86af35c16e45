//! `runout run`: a job's paths through the science, into one output folder.

use crate::app::error::{fatal, FatalError};
use crate::app::progress::Reporter;
use crate::app::run_output::settings_json;
use crate::app::session::{Session, Source};
use crate::app::{job::Job, settings::Settings};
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
    let fingerprint = job.shard.is_some();
    let session = Session::begin(job, fingerprint)?;
    let out = session.job.inputs.out.clone();
    let inputs = job_file.map(|p| p.display().to_string()).into_iter().collect();
    let end = session.write("run", Source::Compute, settings_json(&settings), inputs, reporter)?;
    let (profiles, runouts, speeds) = end.stages;
    println!(
        "{}; wrote {} in {:.2} s (reading {:.2} s; computing {:.2} s, of thread time {profiles:.2} s on profiles, {runouts:.2} s on beta points and run-outs, {speeds:.2} s on speeds and zones; writing {:.2} s beside it)",
        end.done.counts,
        out.display(),
        end.total,
        end.reading,
        end.computing,
        end.done.writing,
    );
    Ok(end.done.code)
}
