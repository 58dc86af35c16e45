//! A shard's own files (`--shard K/N`), written and read back: each shard
//! keeps its paths' outcomes, exactly, in `runout-shard.bin` beside its
//! outputs (a length and the postcard encoding of each, SHA-256 over all),
//! and what it was run with in `runout-shard.json`. `runout merge`
//! (app/merge.rs) opens the N shards of one run here, checked to be whole
//! and alike, and reads their outcomes back in input order.

use crate::io::input::dem::DemInfo;
use crate::io::input::paths::VectorFeature;
use crate::io::output::error::WriteError;
use crate::outcome::shard::Shard;
use crate::outcome::{stable_hash, PathOutcome, StableHasher};
use geo::Coord;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// Shards that cannot be merged, in words that say what to do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShardError {
    /// A shard's files cannot be read, or are damaged, edited or of
    /// another version.
    #[error("{0}")]
    Unreadable(String),
    /// The shards given are not the whole of one run on these inputs.
    #[error("{0}")]
    NotOneRun(String),
}

/// A shard's files that cannot be read as the shard wrote them.
fn unreadable(msg: impl Into<String>) -> ShardError {
    ShardError::Unreadable(msg.into())
}

/// Shards that are not the whole of one run.
fn not_one_run(msg: impl Into<String>) -> ShardError {
    ShardError::NotOneRun(msg.into())
}

/// The outcomes of a shard's paths, in input order.
pub const OUTCOMES: &str = "runout-shard.bin";
/// What a shard was run with.
pub const SHARD_INFO: &str = "runout-shard.json";
/// The layout of `runout-shard.bin`; merge refuses any other.
const FORMAT: u32 = 8;
/// No outcome is larger: a bound on what reading a damaged file allocates
/// (a path of `line_checks::MAX_PROFILE_POINTS` points is far below it).
const MAX_RECORD: usize = 1 << 30;

/// What the inputs were when the shard ran: merge checks that it reads
/// the same, and names what differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LayerPrint {
    /// Features in the whole layer (every shard's).
    pub paths: usize,
    /// `outcome::stable_hash` of their ids, in input order, one per line.
    pub ids_hash: u64,
    /// Of their geometry (in the DEM's CRS) and attributes, in input order.
    pub geometry_hash: u64,
    /// Of the split points and beta lines each path took, and the ranges
    /// layer's polygons.
    pub splits_hash: u64,
    /// Of the DEM: its size, transform and CRS, and a 5 x 5 sample of its cells.
    pub dem_hash: u64,
}

impl LayerPrint {
    pub fn of(
        features: &[VectorFeature],
        splits: &[crate::io::input::split::PathSplits],
        beta_lines: &[crate::io::input::beta_lines::PathBetaLine],
        ranges: Option<&crate::io::input::range_areas::RangeAreas>,
        dem: &DemInfo,
        dem_cells_hash: u64,
    ) -> LayerPrint {
        let (mut ids, mut geometry, mut split_points, mut terrain) =
            (StableHasher::new(), StableHasher::new(), StableHasher::new(), StableHasher::new());
        for f in features {
            ids.write(f.id.as_bytes());
            ids.write(b"\n");
            match &f.coords {
                Ok(c) => c.iter().for_each(|p| {
                    geometry.write_f64(p.x);
                    geometry.write_f64(p.y);
                }),
                Err(e) => geometry.write(e.to_string().as_bytes()),
            }
            let a = &f.attributes;
            for v in [
                a.as_ref().ok().and_then(|a| a.mu0),
                a.as_ref().ok().and_then(|a| a.n),
                a.as_ref().ok().and_then(|a| a.width),
                a.as_ref().ok().and_then(|a| a.beta_x),
            ] {
                geometry.write_f64(v.unwrap_or(f64::NAN));
            }
            if let Err(e) = a {
                geometry.write(e.to_string().as_bytes());
            }
            geometry.write(f.name.as_bytes());
            geometry.write(b"\n");
            geometry.write(f.range.as_deref().unwrap_or("").as_bytes());
            geometry.write(b"\n");
        }
        for (i, splits) in splits.iter().enumerate() {
            let pts: Vec<Coord<f64>> = match splits {
                Ok(pts) => pts.clone(),
                Err(t) => vec![t.first.1, t.second.1],
            };
            for p in pts {
                split_points.write(&(i as u64).to_le_bytes());
                split_points.write_f64(p.x);
                split_points.write_f64(p.y);
            }
        }
        for (i, line) in beta_lines.iter().enumerate() {
            split_points.write(&(i as u64).to_le_bytes());
            match line {
                Ok(Some((id, at))) => {
                    split_points.write(id.as_bytes());
                    split_points.write_f64(at.x);
                    split_points.write_f64(at.y);
                }
                Ok(None) => {}
                Err(e) => split_points.write(e.to_string().as_bytes()),
            }
        }
        for area in ranges.map_or(&[][..], |r| &r.areas[..]) {
            split_points.write(area.id.as_bytes());
            split_points.write(area.range.as_bytes());
            for c in area
                .shape
                .0
                .iter()
                .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
                .flat_map(|r| r.0.iter())
            {
                split_points.write_f64(c.x);
                split_points.write_f64(c.y);
            }
        }
        let g = &dem.geometry;
        terrain.write(&(g.cols as u64).to_le_bytes());
        terrain.write(&(g.rows as u64).to_le_bytes());
        for v in [g.origin_x, g.origin_y, g.cell_x, g.cell_y] {
            terrain.write_f64(v);
        }
        terrain.write(&dem_cells_hash.to_le_bytes());
        terrain.write(dem.crs_wkt.as_bytes());
        LayerPrint {
            paths: features.len(),
            ids_hash: ids.finish(),
            geometry_hash: geometry.finish(),
            splits_hash: split_points.finish(),
            dem_hash: terrain.finish(),
        }
    }

    /// What differs between two prints, in words.
    pub fn differences(&self, other: &LayerPrint) -> Vec<&'static str> {
        let mut v = Vec::new();
        if (self.paths, self.ids_hash) != (other.paths, other.ids_hash) {
            v.push("the paths (their number or ids)");
        }
        if self.geometry_hash != other.geometry_hash {
            v.push("the paths' geometry or attributes");
        }
        if self.splits_hash != other.splits_hash {
            v.push("the split points, beta lines or ranges");
        }
        if self.dem_hash != other.dem_hash {
            v.push("the DEM");
        }
        v
    }
}

/// `runout-shard.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShardInfo {
    pub format: u32,
    pub version: String,
    /// "K/N".
    pub shard: String,
    pub layer: LayerPrint,
    /// The run's settings as given (the job file's and the flags, merged).
    pub settings: serde_json::Value,
    /// `settings_print` of them: a hand-edited setting is found out.
    pub settings_hash: u64,
    /// Paths in this shard.
    pub outcomes: usize,
    /// SHA-256 of runout-shard.bin: a damaged or edited file is found out.
    pub outcomes_sha256: String,
    /// The DEM's blocks the shard read: (tile column, tile row, CRC-32 of
    /// its cells); merge checks them against the other shards and the DEM.
    /// (Absent from an older shard, which the format check then refuses.)
    #[serde(default)]
    pub dem_blocks: Vec<(usize, usize, u32)>,
    /// SHA-256 of this manifest itself as JSON, with this field empty: an
    /// edit (a block list emptied, a checksum replaced) is found out.
    #[serde(default)]
    pub sha256: String,
}

/// A SHA-256 digest in hex.
fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

impl ShardInfo {
    /// The digest of this manifest with its own `sha256` left empty.
    fn digest(&self) -> String {
        use sha2::Digest;
        // As a JSON value, its keys sorted: the digest of the text any
        // JSON library writes from the same fields.
        let bare = serde_json::to_value(ShardInfo { sha256: String::new(), ..self.clone() }).unwrap_or_default();
        hex(&sha2::Sha256::digest(bare.to_string()))
    }
}

/// The settings that make the results, hashed.
fn settings_print(settings: &serde_json::Value) -> u64 {
    stable_hash(&without_shard(settings).to_string())
}

/// Writes a shard's outcomes as its chunks come, each a length and its
/// postcard encoding.
pub struct OutcomeWriter {
    file: BufWriter<File>,
    dir: PathBuf,
    count: usize,
    digest: sha2::Sha256,
}

impl OutcomeWriter {
    pub fn create(dir: &Path) -> Result<OutcomeWriter, WriteError> {
        let file = File::create(dir.join(OUTCOMES))?;
        Ok(OutcomeWriter {
            file: BufWriter::with_capacity(1 << 20, file),
            dir: dir.to_path_buf(),
            count: 0,
            digest: sha2::Digest::new(),
        })
    }

    pub fn append(&mut self, chunk: &[PathOutcome]) -> Result<(), WriteError> {
        for r in chunk {
            let bytes =
                postcard::to_stdvec(r).map_err(|e| WriteError::Content(format!("cannot encode {}: {e}", r.label())))?;
            let len = (bytes.len() as u64).to_le_bytes();
            self.file.write_all(&len)?;
            self.file.write_all(&bytes)?;
            sha2::Digest::update(&mut self.digest, len);
            sha2::Digest::update(&mut self.digest, &bytes);
            self.count += 1;
        }
        Ok(())
    }

    /// Closes the outcomes and writes `runout-shard.json` beside them.
    pub fn finish(
        self,
        shard: Shard,
        layer: LayerPrint,
        settings: serde_json::Value,
        dem_blocks: Vec<(usize, usize, u32)>,
    ) -> Result<(), WriteError> {
        let mut file = self.file.into_inner().map_err(|e| WriteError::from(e.into_error()))?;
        file.flush()?;
        let mut info = ShardInfo {
            format: FORMAT,
            version: env!("CARGO_PKG_VERSION").into(),
            shard: shard.to_string(),
            layer,
            settings_hash: settings_print(&settings),
            settings,
            outcomes: self.count,
            outcomes_sha256: hex(&sha2::Digest::finalize(self.digest)),
            dem_blocks,
            sha256: String::new(),
        };
        info.sha256 = info.digest();
        let text = serde_json::to_string_pretty(&info).map_err(|e| WriteError::Content(e.to_string()))?;
        Ok(std::fs::write(self.dir.join(SHARD_INFO), text + "\n")?)
    }
}

/// Reads a shard's outcomes back, one at a time.
pub struct OutcomeReader {
    file: BufReader<File>,
    path: PathBuf,
    left: usize,
    digest: sha2::Sha256,
    /// The SHA-256 the shard wrote, checked once the last outcome is read.
    expected: String,
    /// The shard's manifest lists no DEM block: then none of its paths
    /// may have read the DEM.
    no_blocks: bool,
}

impl OutcomeReader {
    fn open(dir: &Path, info: &ShardInfo) -> Result<OutcomeReader, ShardError> {
        let path = dir.join(OUTCOMES);
        let file = File::open(&path)
            .map_err(|e| unreadable(format!("cannot read {}: {}", path.display(), crate::io::words::io_words(&e))))?;
        Ok(OutcomeReader {
            file: BufReader::with_capacity(1 << 20, file),
            path,
            left: info.outcomes,
            digest: sha2::Digest::new(),
            expected: info.outcomes_sha256.clone(),
            no_blocks: info.dem_blocks.is_empty(),
        })
    }

    fn next_outcome(&mut self) -> Result<Option<PathOutcome>, ShardError> {
        if self.left == 0 {
            return Ok(None);
        }
        let damaged =
            |what: String| unreadable(format!("{} is damaged ({what}): run the shard again", self.path.display()));
        let mut len = [0u8; 8];
        self.file.read_exact(&mut len).map_err(|e| damaged(e.to_string()))?;
        let len = u64::from_le_bytes(len) as usize;
        if len > MAX_RECORD {
            return Err(damaged(format!("a record of {len} bytes")));
        }
        let mut bytes = vec![0u8; len];
        self.file.read_exact(&mut bytes).map_err(|e| damaged(e.to_string()))?;
        sha2::Digest::update(&mut self.digest, (len as u64).to_le_bytes());
        sha2::Digest::update(&mut self.digest, &bytes);
        self.left -= 1;
        if self.left == 0 {
            // The whole file read: any byte changed since the shard wrote it
            // shows here, before the merged run is put in place.
            let digest = hex(&sha2::Digest::finalize(std::mem::take(&mut self.digest)));
            let mut rest = [0u8; 1];
            if digest != self.expected || self.file.read(&mut rest).map_err(|e| damaged(e.to_string()))? != 0 {
                return Err(damaged("its checksum is not the one the shard wrote".into()));
            }
        }
        let outcome: PathOutcome = postcard::from_bytes(&bytes).map_err(|e| damaged(e.to_string()))?;
        // A path with a profile read the DEM: its blocks must be listed,
        // for merge to check them against the DEM it reads now.
        if self.no_blocks && outcome.profile.is_some() {
            return Err(unreadable(format!(
                "{}: its manifest lists no DEM blocks, yet {} has a profile read from the DEM: the shard's DEM cannot be checked; run the shard again",
                self.path.display(),
                outcome.label()
            )));
        }
        Ok(Some(outcome))
    }
}

/// The shards of one run, checked to be whole and alike.
pub struct Shards {
    /// The run's settings, without the shard's own (`without_shard`).
    pub settings: serde_json::Value,
    pub layer: LayerPrint,
    /// Every DEM block the shards read, with its CRC-32.
    pub dem_blocks: Vec<(usize, usize, u32)>,
    readers: Vec<(OutcomeReader, Option<PathOutcome>)>,
}

impl Shards {
    /// Opens the shards in `dirs`: all N of one run, each once, run with
    /// the same settings on the same paths.
    pub fn open(dirs: &[PathBuf]) -> Result<Shards, ShardError> {
        if dirs.is_empty() {
            return Err(not_one_run("give the output folders of the shards to merge"));
        }
        let mut found: BTreeMap<u64, (PathBuf, ShardInfo)> = BTreeMap::new();
        let mut n = None;
        for dir in dirs {
            let info = read_info(dir)?;
            let shard: Shard =
                info.shard.parse().map_err(|e| unreadable(format!("{}: {e}", dir.join(SHARD_INFO).display())))?;
            match n {
                None => n = Some(shard.n),
                Some(n) if n != shard.n => {
                    return Err(not_one_run(format!(
                        "{} is shard {shard} but {} is of {n} shards: merge the shards of one run",
                        dir.display(),
                        found.values().next().map_or(String::new(), |(d, _)| d.display().to_string()),
                    )))
                }
                Some(_) => {}
            }
            if let Some((other, _)) = found.get(&shard.k) {
                return Err(not_one_run(format!(
                    "{} and {} are both shard {shard}: give each shard once",
                    other.display(),
                    dir.display()
                )));
            }
            found.insert(shard.k, (dir.clone(), info));
        }
        let n = n.unwrap_or(0);
        let missing: Vec<String> = (1..=n).filter(|k| !found.contains_key(k)).map(|k| format!("{k}/{n}")).collect();
        if !missing.is_empty() {
            return Err(not_one_run(format!(
                "shard {} missing: give the folders of all {n} shards (a shard that failed must be run again)",
                missing.join(", ")
            )));
        }
        let (first_dir, first) = found.values().next().map(|(d, i)| (d.clone(), i.clone())).unwrap();
        let bare = without_shard(&first.settings);
        for (dir, info) in found.values() {
            if settings_print(&info.settings) != info.settings_hash {
                return Err(unreadable(format!(
                    "{} holds settings other than the ones its shard ran with (edited by hand?): run the shard again",
                    dir.join(SHARD_INFO).display()
                )));
            }
            if info.layer != first.layer {
                return Err(not_one_run(format!(
                    "{} and {} were run on different inputs ({}): run every shard on the same ones",
                    first_dir.display(),
                    dir.display(),
                    first.layer.differences(&info.layer).join(", ")
                )));
            }
            if without_shard(&info.settings) != bare {
                return Err(not_one_run(format!(
                    "{} and {} were run with different settings ({}): run every shard with the same job",
                    first_dir.display(),
                    dir.display(),
                    differences(&bare, &without_shard(&info.settings)).join(", ")
                )));
            }
        }
        // A block read by two shards is the same in both: else they read
        // two DEMs.
        let mut dem_blocks: std::collections::BTreeMap<(usize, usize), (u32, &std::path::Path)> = Default::default();
        for (dir, info) in found.values() {
            for &(c, r, crc) in &info.dem_blocks {
                match dem_blocks.get(&(c, r)) {
                    Some(&(other, other_dir)) if other != crc => {
                        return Err(not_one_run(format!(
                            "{} and {} read different DEMs (their block {c},{r} of {tile} x {tile} cells differs): run every shard on the same DEM",
                            other_dir.display(),
                            dir.display(),
                            tile = crate::io::input::dem::TILE
                        )))
                    }
                    Some(_) => {}
                    None => {
                        dem_blocks.insert((c, r), (crc, dir.as_path()));
                    }
                }
            }
        }
        let dem_blocks: Vec<(usize, usize, u32)> =
            dem_blocks.into_iter().map(|((c, r), (crc, _))| (c, r, crc)).collect();
        let mut readers = Vec::with_capacity(found.len());
        for (dir, info) in found.values() {
            let mut r = OutcomeReader::open(dir, info)?;
            let head = r.next_outcome()?;
            readers.push((r, head));
        }
        Ok(Shards { settings: bare, layer: first.layer, dem_blocks, readers })
    }

    /// The next path in input order, from whichever shard holds it.
    pub fn next_outcome(&mut self) -> Result<Option<PathOutcome>, ShardError> {
        let lowest =
            self.readers.iter().enumerate().filter_map(|(i, (_, head))| head.as_ref().map(|h| (h.index, i))).min();
        let Some((_, i)) = lowest else { return Ok(None) };
        let (reader, head) = &mut self.readers[i];
        let next = reader.next_outcome()?;
        Ok(std::mem::replace(head, next))
    }
}

fn read_info(dir: &Path) -> Result<ShardInfo, ShardError> {
    let path = dir.join(SHARD_INFO);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        let why = if e.kind() == std::io::ErrorKind::NotFound {
            "not there: is this the --out of a `runout run --shard K/N` that finished?".to_string()
        } else {
            crate::io::words::io_words(&e)
        };
        unreadable(format!("cannot read {}: {why}", path.display()))
    })?;
    let info: ShardInfo = serde_json::from_str(&text)
        .map_err(|e| unreadable(format!("{} is damaged ({e}): run the shard again", path.display())))?;
    if info.format != FORMAT {
        return Err(unreadable(format!(
            "{} was written by runout {} in another layout: run the shards and merge with one version",
            path.display(),
            info.version
        )));
    }
    if info.sha256 != info.digest() {
        return Err(unreadable(format!(
            "{} is not the manifest its shard wrote (its SHA-256 differs: edited by hand?): run the shard again",
            path.display()
        )));
    }
    Ok(info)
}

/// The settings that make the run's results: all but the shard and what
/// belongs to the machine a shard ran on (its folder, threads, cache).
fn without_shard(settings: &serde_json::Value) -> serde_json::Value {
    let mut s = settings.clone();
    if let Some(m) = s.as_object_mut() {
        for key in ["shard", "out", "threads", "cache_mb"] {
            m.remove(key);
        }
    }
    s
}

/// The settings that differ between two shards, by name.
fn differences(a: &serde_json::Value, b: &serde_json::Value) -> Vec<String> {
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else { return vec![] };
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter().filter(|k| a.get(*k) != b.get(*k)).map(|k| k.replace('_', "-")).collect()
}
