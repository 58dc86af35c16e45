//! The terrain model: any raster GDAL opens, read only in the tiles that the
//! paths cross.

use super::{bad_input, Input, InputError};
use crate::io::crs;
use crate::io::input::tiles::TiledGrid;
use crate::science::grid::{Cells, GridGeometry};
use gdal::spatial_ref::SpatialRef;
use gdal::Dataset;
use geo::Coord;

/// Cells per tile side when reading the DEM.
pub const TILE: usize = 256;

/// Bytes of decoded tiles held where a run sets no budget (`runout fit`).
const DEFAULT_TILE_CACHE: usize = 128 << 20;

/// The DEM's tiles as read, shared by every worker: neighbouring paths
/// cross the same tiles, and each is decoded once while it is held, not once
/// per path. Least recently used tiles go first once `budget` bytes are
/// held; a tile is the same read from here or from the file, so results do
/// not depend on what is held.
#[derive(Debug)]
pub struct TileCache {
    budget: usize,
    held: std::sync::Mutex<CacheState>,
}

/// A tile's cells, and when it was last used.
type Held = (std::sync::Arc<Cells>, u64);

#[derive(Debug, Default)]
struct CacheState {
    tiles: std::collections::HashMap<(usize, usize), Held>,
    bytes: usize,
    clock: u64,
}

impl TileCache {
    pub fn new(budget_bytes: usize) -> TileCache {
        TileCache { budget: budget_bytes, held: std::sync::Mutex::new(CacheState::default()) }
    }

    fn get(&self, key: (usize, usize)) -> Option<std::sync::Arc<Cells>> {
        let mut s = self.held.lock().unwrap_or_else(|e| e.into_inner());
        s.clock += 1;
        let now = s.clock;
        s.tiles.get_mut(&key).map(|(t, used)| {
            *used = now;
            t.clone()
        })
    }

    fn put(&self, key: (usize, usize), tile: std::sync::Arc<Cells>) {
        let size = tile.bytes();
        if size > self.budget {
            return;
        }
        let mut s = self.held.lock().unwrap_or_else(|e| e.into_inner());
        while s.bytes + size > self.budget {
            let Some(oldest) = s.tiles.iter().min_by_key(|(_, (_, used))| *used).map(|(k, _)| *k) else { break };
            if let Some((t, _)) = s.tiles.remove(&oldest) {
                s.bytes -= t.bytes();
            }
        }
        s.clock += 1;
        let now = s.clock;
        if s.tiles.insert(key, (tile, now)).is_none() {
            s.bytes += size;
        }
    }
}

/// The cells of the tiles read that hold no elevation terrain has (docs/science.md
/// section 1: `crate::science::profile::plausible_elevation`), each tile counted
/// once, for one warning about the whole DEM; the paths over them have
/// their own errors.
#[derive(Debug, Default)]
pub struct ArtefactTally {
    state: std::sync::Mutex<TallyState>,
}

#[derive(Debug, Default)]
struct TallyState {
    tiles: std::collections::HashSet<(usize, usize)>,
    cells: u64,
    /// The first such cell in row, then column order (the same whatever
    /// order the workers read the tiles in): row, column, value.
    first: Option<(usize, usize, f64)>,
}

impl ArtefactTally {
    /// Counts the implausible cells of a tile read for the first time (a
    /// tile read again after the cache let it go is not scanned again).
    fn count(&self, key: (usize, usize), origin: (usize, usize), width: usize, cells: &Cells, nodata: Option<f64>) {
        if self.state.lock().unwrap_or_else(|e| e.into_inner()).tiles.contains(&key) {
            return;
        }
        let mut found = 0u64;
        let mut first = None;
        let mut check = |i: usize, v: f64| {
            if !crate::science::grid::is_nodata(v, nodata) {
                found += 1;
                if first.is_none() {
                    first = Some((origin.1 + i / width, origin.0 + i % width, v));
                }
            }
        };
        // A plausible elevation is never counted: only the rest (NaN among
        // them) are checked for the DEM's nodata. Most tiles have none,
        // which one branch-free pass over the tile shows.
        use crate::science::profile::{plausible_elevation, PLAUSIBLE_Z};
        let (lo, hi) = (*PLAUSIBLE_Z.start(), *PLAUSIBLE_Z.end());
        let all_plausible = match cells {
            Cells::F32(c) => c.iter().fold(true, |ok, &v| ok & (f64::from(v) >= lo) & (f64::from(v) <= hi)),
            Cells::F64(c) => c.iter().fold(true, |ok, &v| ok & (v >= lo) & (v <= hi)),
        };
        if all_plausible {
            self.state.lock().unwrap_or_else(|e| e.into_inner()).tiles.insert(key);
            return;
        }
        match cells {
            Cells::F32(c) => c
                .iter()
                .enumerate()
                .filter(|(_, &v)| !plausible_elevation(f64::from(v)))
                .for_each(|(i, &v)| check(i, f64::from(v))),
            Cells::F64(c) => {
                c.iter().enumerate().filter(|(_, &v)| !plausible_elevation(v)).for_each(|(i, &v)| check(i, v))
            }
        }
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if !s.tiles.insert(key) || found == 0 {
            return;
        }
        s.cells += found;
        if let Some(f) = first {
            if s.first.is_none_or(|(r, c, _)| (f.0, f.1) < (r, c)) {
                s.first = Some(f);
            }
        }
    }
}

/// What is known of the DEM once opened; shared by all workers.
#[derive(Debug, Clone)]
pub struct DemInfo {
    /// The DEM as given (a mosaic of tiles: their VRT in memory).
    pub path: String,
    /// What GDAL reads the cells from: `path`, or a text grid's tiled copy.
    source: String,
    /// A text grid's tiled copy: held, never read, so that its folder is
    /// removed with the last handle on the DEM.
    _copy: Option<std::sync::Arc<tempfile::TempDir>>,
    /// A text grid's elevation range, read from the grid itself as it was
    /// copied: GDAL's approximate statistics sample a file's own blocks
    /// (a text grid's rows), so the copy's tiles would give other figures.
    text_grid_range: Option<Option<(f64, f64)>>,
    pub geometry: GridGeometry,
    pub nodata: Option<f64>,
    scale: f64,
    offset: f64,
    /// The cells are exactly 32-bit floats (a Float32 or integer band of
    /// up to 16 bits, unscaled): tiles hold them so.
    f32_exact: bool,
    /// The DEM's CRS as WKT (given by `--dem-crs` where the file has none).
    pub crs_wkt: String,
    pub crs_name: String,
    /// What opening it found worth saying (a CRS overridden by --dem-crs).
    pub warnings: Vec<String>,
    /// A DEM given as a folder or glob of tiles: their index. `path` is
    /// then their mosaic, a VRT in memory.
    pub tiles: Option<std::sync::Arc<super::mosaic::TileIndex>>,
    /// The tiles read so far, shared by the workers' readers.
    pub cache: std::sync::Arc<TileCache>,
    /// Cells that are no terrain in the tiles read.
    pub artefacts: std::sync::Arc<ArtefactTally>,
    /// Where asked for (a shard, a merge): the CRC-32 of each tile read, by
    /// tile, so that `runout merge` can tell the DEM the shards read.
    pub block_sums: Option<std::sync::Arc<std::sync::Mutex<BlockSums>>>,
}

/// CRC-32 of each DEM tile read, by (tile column, tile row).
pub type BlockSums = std::collections::BTreeMap<(usize, usize), u32>;

/// CRC-32 of a tile's cells (as 64-bit floats, little-endian): the same
/// whatever the band's type or the tile's reader.
pub fn cells_crc(cells: &Cells) -> u32 {
    // Through a small buffer: no copy of the tile.
    let mut h = crc32fast::Hasher::new();
    let mut buf = [0u8; 8 * 1024];
    let mut n = 0;
    for i in 0..cells.len() {
        buf[n..n + 8].copy_from_slice(&cells.get(i).to_le_bytes());
        n += 8;
        if n == buf.len() {
            h.update(&buf);
            n = 0;
        }
    }
    h.update(&buf[..n]);
    h.finalize()
}

impl DemInfo {
    /// Opens the DEM and checks that it can serve as a terrain model in metres.
    pub fn open(given: &str, dem_crs: Option<&str>) -> Result<DemInfo, InputError> {
        let (path, tiles) = if super::mosaic::is_mosaic(given) {
            static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
            let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let vrt = format!("/vsimem/runout/dem-{}-{n}.vrt", std::process::id());
            let index = super::mosaic::build(given, &vrt)?;
            (vrt, Some(std::sync::Arc::new(index)))
        } else {
            (given.to_string(), None)
        };
        let mut info = DemInfo::open_raster(&path, dem_crs).map_err(|e| match (&tiles, e) {
            // Errors name the tiles as given, not their mosaic in memory.
            (Some(_), InputError::Unusable { input, problem, .. }) => {
                InputError::Unusable { input, path: given.to_string(), problem }
            }
            (_, e) => e,
        })?;
        info.tiles = tiles;
        Ok(info)
    }

    /// The warning about the whole DEM's impossible cells in the tiles the
    /// paths crossed, where there are any.
    pub fn artefact_warning(&self) -> Option<String> {
        let s = self.artefacts.state.lock().unwrap_or_else(|e| e.into_inner());
        let (row, col, v) = s.first?;
        let Coord { x, y } = self.geometry.cell_centre(col, row);
        let range = crate::science::profile::PLAUSIBLE_Z;
        Some(format!(
            "the DEM {} holds {} {} outside {:.0} to {:.0} m in the tiles the paths cross, the first at ({x:.1}, {y:.1}) with {}: \
             undeclared nodata or spikes; the paths over them have errors; declare the nodata value with `gdal_edit -a_nodata VALUE DEM`, or fill the cells",
            self.path,
            s.cells,
            if s.cells == 1 { "cell" } else { "cells" },
            range.start(),
            range.end(),
            crate::science::profile::value_words(v)
        ))
    }

    /// Keeps the CRC-32 of every tile read (`block_sums`).
    pub fn with_block_sums(mut self) -> DemInfo {
        self.block_sums = Some(Default::default());
        self
    }

    /// The tiles read so far with their CRC-32, in tile order.
    pub fn block_sums(&self) -> Vec<(usize, usize, u32)> {
        self.block_sums.as_ref().map_or_else(Vec::new, |b| {
            b.lock().unwrap_or_else(|e| e.into_inner()).iter().map(|(&(c, r), &crc)| (c, r, crc)).collect()
        })
    }

    /// Holds at most `bytes` of decoded tiles for the workers to share.
    pub fn with_tile_cache(mut self, bytes: usize) -> DemInfo {
        self.cache = std::sync::Arc::new(TileCache::new(bytes));
        self
    }

    fn open_raster(path: &str, dem_crs: Option<&str>) -> Result<DemInfo, InputError> {
        let ds = open_dataset(path)?;
        let gt = ds.geo_transform().map_err(|_| {
            bad_input(
                Input::Dem,
                path,
                "has no georeferencing: give it a geotransform (a world file, or gdal_translate -a_ullr)",
            )
        })?;
        if gt[2] != 0.0 || gt[4] != 0.0 {
            return Err(bad_input(Input::Dem, path, "is rotated: warp it north-up first (gdalwarp)"));
        }
        if !(gt[1] > 0.0 && gt[1].is_finite() && gt[5] != 0.0 && gt[5].is_finite()) {
            use crate::science::numbers::shown;
            return Err(bad_input(
                Input::Dem,
                path,
                format!(
                    "has cells {} m wide and {} m high: a DEM's cells have a size above 0 (an .asc's `cellsize` in its header)",
                    shown(gt[1]),
                    shown(gt[5].abs())
                ),
            ));
        }
        let (cols, rows) = ds.raster_size();
        if cols < 2 || rows < 2 {
            return Err(bad_input(Input::Dem, path, format!("has only {cols} x {rows} cells")));
        }
        let bands = ds.raster_count();
        if bands != 1 {
            return Err(bad_input(
                Input::Dem,
                path,
                format!("has {bands} bands, and a DEM has one, of elevations: take the band that holds them with gdal_translate -b N"),
            ));
        }
        let band = ds.rasterband(1).map_err(|_| bad_input(Input::Dem, path, "has no raster band"))?;
        let driver = ds.driver().short_name();
        let text_grid = TEXT_GRIDS.contains(&driver.as_str());
        // A cell read now: a DEM whose cells cannot be read at all (a VRT
        // whose source is missing) stops the run before anything is
        // written, rather than failing every path. One cell, the raster's
        // centre, from the smallest overview where there is one: one block
        // decoded (a 5 x 5 sample decodes up to 25, 0.03 s of a run's
        // start on a 5000 x 5000 DEFLATE GeoTIFF). A text grid's copy
        // below reads every cell.
        if !text_grid {
            read_sample(&band, (1, 1), path)?;
        }
        let mut warnings = Vec::new();
        let srs = match dem_crs {
            Some(def) => {
                let given = crs::parse(def)?;
                if let Ok(own) = ds.spatial_ref() {
                    let own = crs::traditional(own);
                    if own.to_wkt().ok() != given.to_wkt().ok() {
                        warnings.push(format!(
                            "DEM {path} carries {}, but --dem-crs {def} was given: using {}",
                            crs::describe(&own),
                            crs::describe(&given)
                        ));
                    }
                }
                given
            }
            None => ds.spatial_ref().map(crs::traditional).map_err(|_| {
                bad_input(
                    Input::Dem,
                    path,
                    "has no CRS (an .asc without .prj?): give it with --dem-crs EPSG:N (or dem_crs in the job file)",
                )
            })?,
        };
        check_metric(&srs, path)?;
        let (scale, offset) = (band.scale().unwrap_or(1.0), band.offset().unwrap_or(0.0));
        let (source, copy, text_grid_range) = if text_grid {
            let started = std::time::Instant::now();
            // GDAL reads "1234.5abc" as 1234.5 and "abc" as 0: the file's
            // own text is checked first, where it is a local ESRI grid.
            if driver == "AAIGrid" && std::path::Path::new(path).is_file() {
                let bad = super::text_grid::first_bad_cell(std::path::Path::new(path), cols, rows).map_err(|e| {
                    bad_input(Input::Dem, path, format!("cannot be read: {}", crate::io::words::io_words(&e)))
                })?;
                if let Some(bad) = bad {
                    return Err(bad_input(
                        Input::Dem,
                        path,
                        format!("is an ESRI ASCII grid, and {bad}: mend the file"),
                    ));
                }
            }
            let (source, copy) = tiled_copy(&ds, path)?;
            let range = approx_range(&band, scale, offset);
            // A CRS given with --dem-crs goes into the converted file too.
            let a_srs = dem_crs.map_or(String::new(), |c| format!("-a_srs {c} "));
            warnings.push(format!(
                "DEM {path} is a text grid ({driver}), which GDAL reads from its top for every row: its cells were read once into a tiled GeoTIFF in the temporary folder ({:.1} s); \
                 convert it once with `gdal_translate {a_srs}-co TILED=YES -co COMPRESS=DEFLATE {path} dem.tif` and give dem.tif",
                started.elapsed().as_secs_f64()
            ));
            (source, Some(std::sync::Arc::new(copy)), Some(range))
        } else {
            (path.to_string(), None, None)
        };
        Ok(DemInfo {
            path: path.to_string(),
            source,
            _copy: copy,
            text_grid_range,
            geometry: GridGeometry { origin_x: gt[0], origin_y: gt[3], cell_x: gt[1], cell_y: gt[5], cols, rows },
            nodata: band.no_data_value(),
            scale,
            offset,
            f32_exact: scale == 1.0
                && offset == 0.0
                && matches!(
                    band.band_type(),
                    gdal::raster::GdalDataType::Float32
                        | gdal::raster::GdalDataType::UInt8
                        | gdal::raster::GdalDataType::UInt16
                        | gdal::raster::GdalDataType::Int16
                ),
            crs_wkt: srs
                .to_wkt()
                .map_err(|e| bad_input(Input::Dem, path, format!("cannot write its CRS as WKT: {e}")))?,
            crs_name: crs::describe(&srs),
            warnings,
            tiles: None,
            cache: std::sync::Arc::new(TileCache::new(DEFAULT_TILE_CACHE)),
            artefacts: Default::default(),
            block_sums: None,
        })
    }

    /// A 5 x 5 sample of its cells over the whole raster, hashed: with its
    /// size, transform and CRS, what tells this DEM from another (a shard
    /// keeps it, `runout merge` checks that the shards read the same).
    pub fn cells_hash(&self) -> Result<u64, InputError> {
        let ds = open_dataset(&self.source)?;
        let band = ds.rasterband(1).map_err(|_| bad_input(Input::Dem, &self.path, "has no raster band"))?;
        let sample = read_sample(&band, (5, 5), &self.path)?;
        let mut cells = crate::outcome::StableHasher::new();
        sample.iter().for_each(|v| cells.write_f64(*v));
        Ok(cells.finish())
    }

    /// The DEM's elevations' range (m), from GDAL's approximate statistics
    /// (an overview, or a sample of its blocks; nothing is written beside
    /// the DEM): the map's colours. None where GDAL cannot tell it.
    pub fn elevation_range(&self) -> Option<(f64, f64)> {
        if let Some(range) = self.text_grid_range {
            return range;
        }
        let ds = open_dataset(&self.source).ok()?;
        approx_range(&ds.rasterband(1).ok()?, self.scale, self.offset)
    }

    /// What GDAL reads the cells from (the file, or a text grid's copy).
    pub(super) fn source(&self) -> &str {
        &self.source
    }

    /// The band's scale and offset, which the cells take.
    pub(super) fn scale_offset(&self) -> (f64, f64) {
        (self.scale, self.offset)
    }

    pub fn srs(&self) -> SpatialRef {
        crs::traditional(SpatialRef::from_wkt(&self.crs_wkt).expect("the DEM's own CRS parses"))
    }

    /// The DEM's extent as (min x, min y, max x, max y).
    pub fn extent(&self) -> (f64, f64, f64, f64) {
        let g = &self.geometry;
        let (x0, x1) = (g.origin_x, g.origin_x + g.cell_x * g.cols as f64);
        let (y0, y1) = (g.origin_y, g.origin_y + g.cell_y * g.rows as f64);
        (x0.min(x1), y0.min(y1), x0.max(x1), y0.max(y1))
    }
}

/// GDAL's drivers of text grids, which find a row by reading the rows
/// before it: every handle on the file (the workers', the elevation
/// range's) parsed it again from the top. 200 paths over a 5000 x 5000
/// ESRI ASCII grid took 13 s and 23 s of CPU on 2 cores, against 0.3 s
/// for the same cells in a GeoTIFF.
const TEXT_GRIDS: [&str; 3] = ["AAIGrid", "GRASSASCIIGrid", "XYZ"];

/// The cells of `ds` (the DEM `path`) copied, in one pass, into a tiled
/// GeoTIFF of runout's tile size in a folder of its own in the temporary
/// folder: the same cells, nodata, scale and offset (GDAL's CreateCopy),
/// read as any tiled GeoTIFF.
fn tiled_copy(ds: &Dataset, path: &str) -> Result<(String, tempfile::TempDir), InputError> {
    let failed = |what: String| {
        bad_input(
            Input::Dem,
            path,
            format!(
                "could not be copied into a tiled GeoTIFF in {}{what}: check the file, and the room in the temporary folder ({})",
                std::env::temp_dir().display(),
                crate::io::words::TEMP_FOLDER_VARIABLES
            ),
        )
    };
    let dir = tempfile::Builder::new().prefix("runout-dem-").tempdir().map_err(|e| failed(format!(" ({e})")))?;
    let copy = dir.path().join("dem.tif");
    // The room the copy needs, checked first: a write error is not always
    // said in words (the bundled build's libtiff prints its "No space
    // left" past GDAL).
    let (cols, rows) = ds.raster_size();
    let cell_bytes = ds.rasterband(1).map_or(8, |b| b.band_type().bytes().max(1));
    let needed = (cols.div_ceil(TILE) * rows.div_ceil(TILE) * TILE * TILE) as u64 * cell_bytes as u64;
    if let Some(free) = crate::io::words::free_bytes(dir.path()).filter(|&free| free < needed) {
        return Err(failed(format!(
            " (the disk is full: the copy needs {:.1} MB and the folder has {:.1} MB free)",
            needed as f64 / 1e6,
            free as f64 / 1e6
        )));
    }
    let driver = gdal::DriverManager::get_driver_by_name("GTiff").map_err(|e| failed(super::gdal_reason(&e)))?;
    let options = gdal::raster::RasterCreationOptions::from_iter([
        "TILED=YES".to_string(),
        format!("BLOCKXSIZE={TILE}"),
        format!("BLOCKYSIZE={TILE}"),
        "BIGTIFF=IF_SAFER".to_string(),
    ]);
    // GDAL writes the last blocks when the copy is closed, and reports a
    // failure then (a full temporary folder) only through its handler.
    let (made, failure) = crate::io::gdal_env::failure_during(|| ds.create_copy(&driver, &copy, &options).map(drop));
    made.map_err(|e| failed(super::gdal_reason(&e)))?;
    if let Some(words) = failure {
        // The folder's own state first: GDAL's words may miss a full disk.
        let words =
            crate::io::words::why_writing_fails(dir.path()).unwrap_or_else(|| crate::io::words::gdal_words(&words));
        return Err(failed(format!(" (GDAL: {words})")));
    }
    Ok((copy.to_string_lossy().into_owned(), dir))
}

/// GDAL's approximate range of `band`'s cells, scaled and offset: None
/// where it cannot tell one.
fn approx_range(band: &gdal::raster::RasterBand, scale: f64, offset: f64) -> Option<(f64, f64)> {
    let m = band.compute_raster_min_max(true).ok()?;
    let (lo, hi) = (m.min * scale + offset, m.max * scale + offset);
    (lo.is_finite() && hi.is_finite() && hi > lo).then_some((lo, hi))
}

/// The whole raster read at `size` cells (nearest neighbour: GDAL takes
/// them from the smallest overview where there is one, a request or two
/// for a cloud-optimised GeoTIFF on a server).
fn read_sample(band: &gdal::raster::RasterBand, size: (usize, usize), path: &str) -> Result<Vec<f64>, InputError> {
    let (cols, rows) = band.size();
    let sample = band.read_as::<f64>((0, 0), (cols, rows), size, None).map_err(|e| {
        bad_input(
            Input::Dem,
            path,
            format!("its cells cannot be read{}: check the files it refers to", super::gdal_reason(&e)),
        )
    })?;
    Ok(sample.into_shape_and_vec().1)
}

/// GDAL's "direct I/O" for an uncompressed GeoTIFF: its cells read
/// straight from the file into runout's tiles rather than through GDAL's
/// block cache (compressed files and sparse blocks take the usual path;
/// the cells are the same either way). On a striped 5000 x 5000 DEM of
/// 100 MB, 200 paths took 0.29 to 0.30 s and 130 MiB against 0.34 to
/// 0.35 s and 251 MiB (2 cores, bundled build), the cache no longer
/// holding every row the paths cross. Only for a file on disk (over the
/// network it would ask the server for each row of each tile of a
/// striped file), and only where the environment does not set it.
const DIRECT_IO: &str = "GTIFF_DIRECT_IO";

fn open_dataset(path: &str) -> Result<Dataset, InputError> {
    super::check_file(Input::Dem, path)?;
    let options = gdal::DatasetOptions { open_flags: gdal::GdalOpenFlags::GDAL_OF_RASTER, ..Default::default() };
    // GDAL reads the option as it opens the file, on this thread.
    let direct = std::env::var_os(DIRECT_IO).is_none() && !super::on_network(path);
    if direct {
        let _ = gdal::config::set_thread_local_config_option(DIRECT_IO, "YES");
    }
    crate::io::gdal_env::forget_messages();
    let opened = Dataset::open_ex(path, options);
    if direct {
        let _ = gdal::config::clear_thread_local_config_option(DIRECT_IO);
    }
    opened.map_err(|e| {
        let reason = super::gdal_reason(&e);
        let what = if std::path::Path::new(path).is_dir() {
            "is a folder, not a raster file".to_string()
        } else if let Some(why) = super::network_failure(path, &super::said_with(&reason)) {
            why
        } else {
            format!("not a raster format GDAL reads{reason}")
        };
        bad_input(Input::Dem, path, what)
    })
}

fn check_metric(srs: &SpatialRef, path: &str) -> Result<(), InputError> {
    if srs.is_geographic() || !srs.is_projected() {
        return Err(bad_input(
            Input::Dem,
            path,
            format!(
                "is in {} with coordinates in degrees: reproject it to a projected CRS in metres (gdalwarp -t_srs EPSG:N)",
                crs::describe(srs)
            ),
        ));
    }
    let unit = srs.linear_units();
    if (unit - 1.0).abs() > 1e-9 {
        return Err(bad_input(
            Input::Dem,
            path,
            format!(
                "is in {} whose unit is {} ({unit} m), not metres: reproject it to a CRS in metres",
                crs::describe(srs),
                srs.linear_units_name().unwrap_or_default()
            ),
        ));
    }
    Ok(())
}

/// One worker's handle on the DEM (GDAL datasets are not shared between
/// threads).
pub struct DemReader {
    info: DemInfo,
    ds: Dataset,
}

impl DemReader {
    pub fn open(info: &DemInfo) -> Result<DemReader, InputError> {
        Ok(DemReader { info: info.clone(), ds: open_dataset(&info.source)? })
    }

    pub fn info(&self) -> &DemInfo {
        &self.info
    }

    /// Reads the tiles that interpolation at `points` needs.
    pub fn grid_for(&self, points: impl IntoIterator<Item = Coord<f64>>) -> Result<TiledGrid, String> {
        let mut grid = TiledGrid::new(
            self.info.geometry,
            self.info.nodata.map(|nd| nd * self.info.scale + self.info.offset),
            TILE,
        );
        for key in grid.tiles_needed(points) {
            if let Some(tile) = self.info.cache.get(key) {
                grid.insert_shared(key, tile);
                continue;
            }
            let (c0, r0, w, _) = grid.tile_window(key);
            let cells = self.read_tile(&grid, key)?;
            self.info.artefacts.count(key, (c0, r0), w, &cells, grid.nodata);
            if let Some(sums) = &self.info.block_sums {
                let crc = cells_crc(&cells);
                sums.lock().unwrap_or_else(|e| e.into_inner()).insert(key, crc);
            }
            let tile = std::sync::Arc::new(cells);
            self.info.cache.put(key, tile.clone());
            grid.insert_shared(key, tile);
        }
        Ok(grid)
    }

    /// The CRC-32 of the tile `key` as the file holds it now.
    pub fn block_sum(&self, key: (usize, usize)) -> Result<u32, String> {
        let g = &self.info.geometry;
        if key.0 * TILE >= g.cols || key.1 * TILE >= g.rows {
            return Err(format!(
                "the DEM {} has no block {},{} ({} x {} cells)",
                self.info.path, key.0, key.1, g.cols, g.rows
            ));
        }
        let grid = TiledGrid::new(self.info.geometry, None, TILE);
        Ok(cells_crc(&self.read_tile(&grid, key)?))
    }

    /// One tile's cells from the file, scaled and offset.
    fn read_tile(&self, grid: &TiledGrid, key: (usize, usize)) -> Result<Cells, String> {
        let band = self.ds.rasterband(1).map_err(|e| e.to_string())?;
        let (c0, r0, w, h) = grid.tile_window(key);
        // GDAL's words said during the read (its error may carry none).
        let failed = |(e, said): (gdal::errors::GdalError, Option<String>)| {
            let words = super::gdal_failure_words(&e);
            let words = match said {
                Some(said) if words == crate::io::words::NO_REASON && !said.trim().is_empty() => {
                    crate::io::words::gdal_words(&said)
                }
                _ => words,
            };
            // A second read of a broken block may fail without a word.
            if words == crate::io::words::NO_REASON {
                format!("its cells at {c0},{r0} could not be read")
            } else {
                format!("its cells at {c0},{r0} could not be read (GDAL: {words})")
            }
        };
        let window = ((c0 as isize, r0 as isize), (w, h), (w, h));
        Ok(if self.info.f32_exact {
            let (r, said) =
                crate::io::gdal_env::failure_during(|| band.read_as::<f32>(window.0, window.1, window.2, None));
            let buf = r.map_err(|e| (e, said)).map_err(failed)?;
            Cells::F32(buf.into_shape_and_vec().1)
        } else {
            let (r, said) =
                crate::io::gdal_env::failure_during(|| band.read_as::<f64>(window.0, window.1, window.2, None));
            let buf = r.map_err(|e| (e, said)).map_err(failed)?;
            let (_, data) = buf.into_shape_and_vec();
            let (scale, offset) = (self.info.scale, self.info.offset);
            Cells::F64(if scale != 1.0 || offset != 0.0 {
                data.into_iter().map(|v| v * scale + offset).collect()
            } else {
                data
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    fn tile(v: f64) -> Arc<Cells> {
        Arc::new(Cells::F64(vec![v; 1000]))
    }

    /// A 10 x 10 DEM in memory (GDAL's /vsimem/), cell (col, row) at
    /// 1000 + 10 row + col, with `changed` raised 5 m.
    fn small_dem(name: &str, changed: Option<(usize, usize)>) -> String {
        let path = format!("/vsimem/runout-test/{name}-{}.tif", std::process::id());
        let driver = gdal::DriverManager::get_driver_by_name("GTiff").unwrap();
        let mut ds = driver.create_with_band_type::<f64, _>(&path, 10, 10, 1).unwrap();
        ds.set_geo_transform(&[500_000.0, 10.0, 0.0, 5_200_000.0, 0.0, -10.0]).unwrap();
        ds.set_spatial_ref(&SpatialRef::from_epsg(32632).unwrap()).unwrap();
        let z =
            (0..100).map(|i| 1000.0 + i as f64 + if changed == Some((i % 10, i / 10)) { 5.0 } else { 0.0 }).collect();
        ds.rasterband(1).unwrap().write((0, 0), (10, 10), &mut gdal::raster::Buffer::new((10, 10), z)).unwrap();
        path
    }

    /// The hash that tells one DEM from another follows GDAL's 5 x 5
    /// nearest-neighbour sample: on 10 x 10 cells, cells 1, 3, 5, 7 and 9
    /// of each row and column ((i + 0.5) x 2). A sampled cell changed
    /// changes it, a cell between them does not.
    #[test]
    fn the_cells_hash_follows_the_sampled_cells() {
        let hash = |name, changed| DemInfo::open(&small_dem(name, changed), None).unwrap().cells_hash().unwrap();
        let same = hash("same", None);
        assert_eq!(hash("same-again", None), same);
        assert_ne!(hash("sampled", Some((3, 7))), same);
        assert_eq!(hash("between", Some((0, 0))), same);
        assert_eq!(hash("between-2", Some((4, 9))), same);
    }

    /// An uncompressed DEM on disk (here in GDAL's memory file system) is
    /// read around GDAL's block cache: a 256 x 256 window of a striped
    /// file adds nothing to it, where GDAL's usual path keeps the 256 rows
    /// it read (256 rows of 1000 cells of 4 bytes: 1 MB). The same cells.
    #[test]
    fn an_uncompressed_dem_on_disk_is_read_around_gdals_cache() {
        let path = format!("/vsimem/runout-test/striped-{}.tif", std::process::id());
        {
            let driver = gdal::DriverManager::get_driver_by_name("GTiff").unwrap();
            let mut ds = driver.create_with_band_type::<f32, _>(&path, 1000, 1000, 1).unwrap();
            ds.set_geo_transform(&[500_000.0, 5.0, 0.0, 5_200_000.0, 0.0, -5.0]).unwrap();
            let z = (0..1_000_000).map(|i| 1000.0 + (i % 1000) as f32 * 0.5).collect();
            ds.rasterband(1)
                .unwrap()
                .write((0, 0), (1000, 1000), &mut gdal::raster::Buffer::new((1000, 1000), z))
                .unwrap();
        }
        // SAFETY: a plain read of GDAL's global counter.
        let used = || unsafe { gdal_sys::GDALGetCacheUsed64() };
        let window =
            |ds: &Dataset| ds.rasterband(1).unwrap().read_as::<f32>((0, 0), (256, 256), (256, 256), None).unwrap();
        let direct = open_dataset(&path).unwrap();
        let before = used();
        let around = window(&direct);
        let added_direct = used() - before;
        let plain = Dataset::open(&path).unwrap();
        let before = used();
        let through = window(&plain);
        let added_plain = used() - before;
        assert_eq!(around.data(), through.data());
        assert_eq!(around.data()[257], 1000.5, "row 1, column 1");
        assert!(added_plain >= 1_000_000, "GDAL's usual path caches the rows: {added_plain} bytes");
        let user = std::env::var(DIRECT_IO).ok();
        if user.as_deref().is_none_or(|v| ["YES", "ON", "TRUE", "1"].contains(&v.to_ascii_uppercase().as_str())) {
            assert!(added_direct < 100_000, "read around the cache: {added_direct} bytes added");
        } else {
            assert!(added_direct >= 1_000_000, "GTIFF_DIRECT_IO={user:?} from the environment wins");
        }
    }

    /// Room for two tiles of 8000 bytes: the least recently used goes.
    #[test]
    fn the_tile_cache_keeps_the_recently_used_within_its_budget() {
        let cache = TileCache::new(16_000);
        cache.put((0, 0), tile(1.0));
        cache.put((1, 0), tile(2.0));
        let first = |c: &TileCache, k| c.get(k).map(|t| t.as_ref().clone());
        assert_eq!(first(&cache, (0, 0)), Some(Cells::F64(vec![1.0; 1000])), "(0, 0) used again");
        cache.put((2, 0), tile(3.0));
        assert!(cache.get((1, 0)).is_none(), "the least recently used went");
        assert_eq!(first(&cache, (0, 0)), Some(Cells::F64(vec![1.0; 1000])));
        assert_eq!(first(&cache, (2, 0)), Some(Cells::F64(vec![3.0; 1000])));
        assert_eq!(cache.held.lock().unwrap().bytes, 16_000);
        // A tile larger than the budget is not held.
        let small = TileCache::new(100);
        small.put((0, 0), tile(1.0));
        assert!(small.get((0, 0)).is_none());
        assert_eq!(small.held.lock().unwrap().bytes, 0);
    }
}
