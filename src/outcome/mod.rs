//! The typed result of one path, as the engine makes it and every writer
//! reads it: plain data over the science's results, no files; and the
//! share of the paths a shard takes ([`shard`]).

pub mod error;
pub mod shard;

pub use error::{AttributeError, BetaLineError, GeometryError, PathError};

use crate::science::analysis::Analysis;
use crate::science::profile::Profile;
use geo::Coord;

/// Per-path model parameters that a path's attributes may carry; a path
/// without one takes the run's value.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PathAttributes {
    pub mu0: Option<f64>,
    pub n: Option<f64>,
    pub width: Option<f64>,
    /// `beta_x_m`: the beta point given by hand, as the horizontal
    /// distance from the top (m).
    pub beta_x: Option<f64>,
}

/// "path 3 (Gar23)", or "path 3" without a name (or with the id as its
/// name), for messages.
pub fn label(id: &str, name: &str) -> String {
    // A name that is the id says nothing more.
    if name.is_empty() || name == id {
        format!("path {id}")
    } else {
        format!("path {id} ({name})")
    }
}

/// One path's outcome: what could be had of its line and profile, and its
/// analysis or the error that stopped it. Each scenario of the analysis
/// carries its own outcome.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PathOutcome {
    pub index: usize,
    pub id: String,
    pub name: String,
    /// The path's own mu0, n and width (none where they could not be read).
    pub attributes: PathAttributes,
    /// The path was drawn uphill and has been turned round.
    pub reversed: bool,
    /// The centreline in the DEM's CRS, top first.
    pub line: Option<Vec<Coord<f64>>>,
    pub profile: Option<Profile>,
    /// Horizontal distance of the (lowest) split point from the top.
    pub split_x: Option<f64>,
    /// The run-out range the path took (its model's range name, or the
    /// name its region or attribute gave); None where it got no range.
    pub range: Option<String>,
    /// That range's model in words, with its parameters and source (a
    /// preset, or a fit file with its N and r): the path's own, which a
    /// region's range may make differ from the run's.
    pub range_model: Option<String>,
    pub analysis: Result<Analysis, PathError>,
}

impl PathOutcome {
    /// "ok", or the path's own error, for paths.csv.
    pub fn status(&self) -> String {
        match &self.analysis {
            Ok(_) => "ok".into(),
            Err(e) => e.to_string(),
        }
    }

    /// "path 3 (Gar23)" for messages.
    pub fn label(&self) -> String {
        label(&self.id, &self.name)
    }

    /// Scenarios with every result, and scenarios without.
    pub fn scenario_counts(&self) -> Option<(usize, usize)> {
        let a = self.analysis.as_ref().ok()?;
        Some((a.complete(), a.scenarios.len() - a.complete()))
    }
}

/// How many paths and scenarios of a run have their results.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    pub paths: usize,
    pub failed_paths: usize,
    pub scenarios: usize,
    pub failed_scenarios: usize,
}

impl Tally {
    pub fn add(&mut self, r: &PathOutcome) {
        self.paths += 1;
        match r.scenario_counts() {
            Some((ok, failed)) => {
                self.scenarios += ok + failed;
                self.failed_scenarios += failed;
            }
            None => self.failed_paths += 1,
        }
    }

    /// Every requested result was computed.
    pub fn complete(&self) -> bool {
        self.failed_paths == 0 && self.failed_scenarios == 0
    }
}

/// FNV-1a, 64 bits: a small hash that is the same on every platform (for
/// shards, and for the plots' file names).
pub fn stable_hash(s: &str) -> u64 {
    let mut h = StableHasher::new();
    h.write(s.as_bytes());
    h.finish()
}

/// `stable_hash` fed piece by piece, so that what is hashed need not be
/// built first.
#[derive(Debug, Clone, Copy)]
pub struct StableHasher(u64);

impl StableHasher {
    pub fn new() -> StableHasher {
        StableHasher(0xcbf2_9ce4_8422_2325)
    }

    pub fn write(&mut self, bytes: &[u8]) {
        self.0 = bytes.iter().fold(self.0, |h, b| (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01b3));
    }

    pub fn write_f64(&mut self, v: f64) {
        self.write(&v.to_bits().to_le_bytes());
    }

    pub fn finish(&self) -> u64 {
        self.0
    }
}

impl Default for StableHasher {
    fn default() -> Self {
        StableHasher::new()
    }
}
