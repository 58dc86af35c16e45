//! A DEM given as tiles: a folder of rasters, or a glob (`tiles/*.tif`), in
//! one CRS and one cell size. GDAL's own mosaic, a VRT built in memory
//! (`gdalbuildvrt`), reads them as one raster, so a path across tile
//! borders gets exactly the profile it gets from the merged DEM; the tiles'
//! extents in an R-tree tell a path over a missing tile which gap it fell in.

use super::{bad_input, Input, InputError};
use gdal::Dataset;
use geo::Coord;
use rstar::{RTree, RTreeObject, AABB};
use std::path::{Path, PathBuf};

/// Raster files a tile folder may hold.
const EXTENSIONS: [&str; 6] = ["tif", "tiff", "asc", "img", "vrt", "bil"];

/// A tile's extent.
#[derive(Debug, Clone, PartialEq)]
struct Tile {
    bbox: AABB<[f64; 2]>,
}

impl RTreeObject for Tile {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        self.bbox
    }
}

/// The tiles of a DEM mosaic.
#[derive(Debug)]
pub struct TileIndex {
    /// The folder or glob given.
    pub source: String,
    /// Where the mosaic's VRT was built.
    vrt: String,
    tree: RTree<Tile>,
}

impl TileIndex {
    /// Does some tile cover `p`?
    pub fn covers(&self, p: Coord<f64>) -> bool {
        self.tree.locate_in_envelope_intersecting(AABB::from_point([p.x, p.y])).next().is_some()
    }
}

/// Is `source` a folder or a glob of tiles rather than one raster?
pub fn is_mosaic(source: &str) -> bool {
    !source.starts_with("/vsi") && (Path::new(source).is_dir() || source.contains('*') || source.contains('?'))
}

/// `name` matches `pattern` with `*` (any run) and `?` (any one character).
fn matches(pattern: &[char], name: &[char]) -> bool {
    match (pattern.first(), name.first()) {
        (None, None) => true,
        (Some('*'), _) => matches(&pattern[1..], name) || (!name.is_empty() && matches(pattern, &name[1..])),
        (Some('?'), Some(_)) => matches(&pattern[1..], &name[1..]),
        (Some(p), Some(n)) if p == n => matches(&pattern[1..], &name[1..]),
        _ => false,
    }
}

/// The tile files of a folder (its rasters) or a glob (in its last part).
fn tile_files(source: &str) -> Result<Vec<PathBuf>, InputError> {
    let bad = |what: String| bad_input(Input::Dem, source, what);
    let (dir, pattern): (PathBuf, Option<Vec<char>>) = if Path::new(source).is_dir() {
        (PathBuf::from(source), None)
    } else {
        let p = Path::new(source);
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let name = p.file_name().map(|n| n.to_string_lossy().chars().collect()).unwrap_or_default();
        if dir.to_string_lossy().contains(['*', '?']) {
            return Err(bad("has a wildcard in a folder name: only the file name may have one".into()));
        }
        (dir.to_path_buf(), Some(name))
    };
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| bad(format!("cannot list {}: {}", dir.display(), crate::io::words::io_words(&e))))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .filter(|p| {
            let name: Vec<char> = p.file_name().unwrap_or_default().to_string_lossy().chars().collect();
            match &pattern {
                Some(pat) => matches(pat, &name),
                None => {
                    p.extension().is_some_and(|e| EXTENSIONS.contains(&e.to_string_lossy().to_lowercase().as_str()))
                }
            }
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(bad(format!("holds no raster tiles ({})", EXTENSIONS.map(|e| format!(".{e}")).join(", "))));
    }
    Ok(files)
}

/// Builds the mosaic of the tiles of `source` as a VRT at `vrt` (a
/// /vsimem/ path or a file), checking that they share one CRS and one cell
/// size; returns their index.
pub fn build(source: &str, vrt: &str) -> Result<TileIndex, InputError> {
    let files = tile_files(source)?;
    let mut datasets = Vec::with_capacity(files.len());
    let mut tiles = Vec::with_capacity(files.len());
    let mut first: Option<(String, f64, f64)> = None;
    for f in &files {
        let name = std::fs::canonicalize(f).unwrap_or_else(|_| f.clone()).to_string_lossy().into_owned();
        let ds = Dataset::open(&name).map_err(|e| {
            bad_input(Input::Dem, &name, format!("is a tile GDAL cannot read{}", super::gdal_reason(&e)))
        })?;
        let gt = ds.geo_transform().map_err(|_| bad_input(Input::Dem, &name, "is a tile without georeferencing"))?;
        let wkt = ds.spatial_ref().and_then(|s| s.to_wkt()).unwrap_or_default();
        match &first {
            None => first = Some((wkt, gt[1], gt[5])),
            Some((w, cx, cy)) => {
                if *w != wkt {
                    return Err(bad_input(
                        Input::Dem,
                        &name,
                        "is in another CRS than the first tile: reproject the tiles to one CRS (gdalwarp)",
                    ));
                }
                if (gt[1] - cx).abs() > 1e-9 * cx.abs() || (gt[5] - cy).abs() > 1e-9 * cy.abs() {
                    return Err(bad_input(
                        Input::Dem,
                        &name,
                        format!("has {} m cells, the first tile {cx} m: resample the tiles to one cell size", gt[1]),
                    ));
                }
            }
        }
        let (cols, rows) = ds.raster_size();
        let (x0, y0) = (gt[0], gt[3]);
        let (x1, y1) = (x0 + gt[1] * cols as f64, y0 + gt[5] * rows as f64);
        tiles.push(Tile { bbox: AABB::from_corners([x0.min(x1), y0.min(y1)], [x0.max(x1), y0.max(y1)]) });
        datasets.push(ds);
    }
    check_overlaps(&files, &datasets, &tiles)?;
    write_vrt(&datasets, vrt).map_err(|e| bad_input(Input::Dem, source, format!("cannot be mosaicked: {e}")))?;
    Ok(TileIndex { source: source.to_string(), vrt: vrt.to_string(), tree: RTree::bulk_load(tiles) })
}

/// Elevations of overlapping tiles this far apart (m) disagree.
const OVERLAP_TOLERANCE_M: f64 = 0.01;

/// Tiles that overlap must agree there, or the mosaic would take one of
/// them silently: 3 x 3 cells of each overlap are compared.
fn check_overlaps(files: &[PathBuf], datasets: &[Dataset], tiles: &[Tile]) -> Result<(), InputError> {
    let value = |ds: &Dataset, x: f64, y: f64| -> Option<f64> {
        let gt = ds.geo_transform().ok()?;
        let (col, row) = (((x - gt[0]) / gt[1]).floor(), ((y - gt[3]) / gt[5]).floor());
        let (cols, rows) = ds.raster_size();
        if col < 0.0 || row < 0.0 || col >= cols as f64 || row >= rows as f64 {
            return None;
        }
        let band = ds.rasterband(1).ok()?;
        let v = band.read_as::<f64>((col as isize, row as isize), (1, 1), (1, 1), None).ok()?.data()[0];
        (Some(v) != band.no_data_value() && v.is_finite()).then_some(v)
    };
    use rstar::primitives::{GeomWithData, Rectangle};
    let index: RTree<GeomWithData<Rectangle<[f64; 2]>, usize>> = RTree::bulk_load(
        tiles.iter().enumerate().map(|(i, t)| GeomWithData::new(Rectangle::from_aabb(t.bbox), i)).collect(),
    );
    for (i, t) in tiles.iter().enumerate() {
        for other in index.locate_in_envelope_intersecting(t.bbox).filter(|o| o.data > i) {
            let (a, b) = (t.bbox, other.geom().envelope());
            let (lo, hi) = (
                [a.lower()[0].max(b.lower()[0]), a.lower()[1].max(b.lower()[1])],
                [a.upper()[0].min(b.upper()[0]), a.upper()[1].min(b.upper()[1])],
            );
            if !(hi[0] > lo[0] && hi[1] > lo[1]) {
                continue; // They touch, no more.
            }
            for (fx, fy) in (1..=3).flat_map(|i| (1..=3).map(move |j| (i as f64 / 4.0, j as f64 / 4.0))) {
                let (x, y) = (lo[0] + fx * (hi[0] - lo[0]), lo[1] + fy * (hi[1] - lo[1]));
                let j = other.data;
                if let (Some(za), Some(zb)) = (value(&datasets[i], x, y), value(&datasets[j], x, y)) {
                    if (za - zb).abs() > OVERLAP_TOLERANCE_M {
                        return Err(bad_input(
                            Input::Dem,
                            &files[j].display().to_string(),
                            format!(
                                "overlaps the tile {} and disagrees with it at ({x:.1}, {y:.1}): {zb:.2} m there, {za:.2} m in the other; clip the tiles so that they do not overlap, or keep one",
                                files[i].display()
                            ),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// GDAL's VRT of `datasets` at `vrt`. Where no tile lies the mosaic holds
/// nodata (the tiles' own value, else -9999), never a made-up 0.
fn write_vrt(datasets: &[Dataset], vrt: &str) -> Result<(), String> {
    let nodata = datasets[0].rasterband(1).ok().and_then(|b| b.no_data_value()).unwrap_or(-9999.0);
    let options =
        gdal::programs::raster::BuildVRTOptions::new(["-vrtnodata", &nodata.to_string()]).map_err(|e| e.to_string())?;
    let out =
        gdal::programs::raster::build_vrt(Some(Path::new(vrt)), datasets, Some(options)).map_err(|e| e.to_string())?;
    drop(out);
    Ok(())
}

/// The mosaic's VRT (for the QGIS project's dem.vrt): a copy of the one
/// built in memory, its tiles named by their absolute paths.
pub fn vrt_bytes(index: &TileIndex) -> Result<Vec<u8>, String> {
    gdal::vsi::call_on_mem_file_bytes(&index.vrt, |b| b.to_vec()).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::matches;

    #[test]
    fn globs_match_file_names() {
        let m = |p: &str, n: &str| matches(&p.chars().collect::<Vec<_>>(), &n.chars().collect::<Vec<_>>());
        assert!(m("*.tif", "a.tif") && m("dem_??.tif", "dem_01.tif") && m("*", "x"));
        assert!(!m("*.tif", "a.tiff") && !m("dem_??.tif", "dem_1.tif") && !m("a*b", "ac"));
    }
}
