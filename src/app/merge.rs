//! `runout merge`: the shards of one run (`--shard K/N`) joined into the
//! outputs of the single run, byte for byte. The shards' outcomes are read
//! back in input order and handed to the writers a single run uses, in the
//! same chunks; the science is not run again.

use crate::app::error::FatalError;
use crate::app::progress::Reporter;
use crate::app::run_output::settings_json;
use crate::app::session::{Session, Source};
use crate::app::{job::Job, settings::Settings};
use crate::io::shard_file::Shards;
use std::path::PathBuf;

/// Joins the shards in `dirs` into `out`. Returns the exit code.
pub fn merge(dirs: Vec<PathBuf>, out: PathBuf, threads: Option<usize>, reporter: &Reporter) -> Result<u8, FatalError> {
    // Merging into a shard's own folder would replace it before it is read.
    let same = |a: &std::path::Path, b: &std::path::Path| match (dunce::canonicalize(a), dunce::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if let Some(shard) = dirs.iter().find(|d| same(d, &out)) {
        return Err(FatalError::Shard(format!(
            "--out {} is one of the shards' folders: merge into a new folder",
            shard.display()
        )));
    }
    let mut shards = Shards::open(&dirs)?;
    let mut settings: Settings = serde_json::from_value(shards.settings.clone()).map_err(|e| {
        FatalError::Shard(format!(
            "the shards' settings cannot be read ({e}): run the shards and merge with one version"
        ))
    })?;
    settings.inputs.out = Some(out);
    settings.threads = threads;
    let job = Job::from_settings(settings.clone())?;
    let session = Session::begin(job, true)?;
    let now = session.prepared.layer.expect("asked for");
    if now != shards.layer {
        return Err(FatalError::Shard(format!(
            "the inputs are not the ones the shards ran on ({} changed): merge before they change, or run the shards again",
            shards.layer.differences(&now).join(", ")
        )));
    }
    check_dem_blocks(&session.prepared.inputs.dem, &shards.dem_blocks)?;
    let out = session.job.inputs.out.clone();
    let inputs = dirs.iter().map(|d| d.display().to_string()).collect();
    let end = session.write("merge", Source::Replay(&mut shards), settings_json(&settings), inputs, reporter)?;
    println!("{}; merged {} shards into {} in {:.2} s", end.done.counts, dirs.len(), out.display(), end.total);
    Ok(end.done.code)
}

/// Every DEM block the shards read is the same in the DEM now: read again,
/// each is summed as the shards summed it.
fn check_dem_blocks(dem: &crate::io::input::dem::DemInfo, blocks: &[(usize, usize, u32)]) -> Result<(), FatalError> {
    if blocks.is_empty() {
        return Ok(());
    }
    let reader = crate::io::input::dem::DemReader::open(dem)?;
    for &(c, r, crc) in blocks {
        let now = reader.block_sum((c, r)).map_err(FatalError::Shard)?;
        if now != crc {
            let tile = crate::io::input::dem::TILE;
            return Err(FatalError::Shard(format!(
                "the DEM {} is not the one the shards read: its block {c},{r} ({tile} x {tile} cells from cell {},{}) differs; merge before it changes, or run the shards again",
                dem.path,
                c * tile,
                r * tile
            )));
        }
    }
    Ok(())
}
