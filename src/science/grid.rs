//! Terrain cells held in memory as square tiles, loaded only where a path
//! needs them, with bilinear interpolation between cell centres.

use crate::science::profile::{Elevation, SampleError};
use geo::Coord;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// North-up raster geometry: origin at the outer corner of cell (0, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridGeometry {
    pub origin_x: f64,
    pub origin_y: f64,
    /// Cell width (m), positive.
    pub cell_x: f64,
    /// Cell height (m), negative for north-up rasters.
    pub cell_y: f64,
    pub cols: usize,
    pub rows: usize,
}

/// The four cells around a position, and the weights of the far ones.
struct Stencil {
    col: usize,
    row: usize,
    tx: f64,
    ty: f64,
}

impl GridGeometry {
    fn stencil(&self, at: Coord<f64>) -> Option<Stencil> {
        let fc = (at.x - self.origin_x) / self.cell_x;
        let fr = (at.y - self.origin_y) / self.cell_y;
        if !(0.0..=self.cols as f64).contains(&fc) || !(0.0..=self.rows as f64).contains(&fr) {
            return None;
        }
        // Cell values sit at cell centres; within the outer half cell the
        // edge value holds.
        let cc = (fc - 0.5).clamp(0.0, (self.cols - 1) as f64);
        let cr = (fr - 0.5).clamp(0.0, (self.rows - 1) as f64);
        let col = (cc.floor() as usize).min(self.cols.saturating_sub(2));
        let row = (cr.floor() as usize).min(self.rows.saturating_sub(2));
        Some(Stencil { col, row, tx: cc - col as f64, ty: cr - row as f64 })
    }

    /// The centre of cell (col, row) in map coordinates.
    pub fn cell_centre(&self, col: usize, row: usize) -> Coord<f64> {
        Coord {
            x: self.origin_x + (col as f64 + 0.5) * self.cell_x,
            y: self.origin_y + (row as f64 + 0.5) * self.cell_y,
        }
    }

    pub fn cell_size(&self) -> f64 {
        self.cell_x.abs().max(self.cell_y.abs())
    }
}

/// A tile's cells, row-major: as 32-bit floats where they are exactly
/// that (a Float32 or integer DEM, unscaled), which halves what a tile
/// holds; else as 64-bit.
#[derive(Debug, Clone, PartialEq)]
pub enum Cells {
    F32(Vec<f32>),
    F64(Vec<f64>),
}

impl Cells {
    pub fn len(&self) -> usize {
        match self {
            Cells::F32(v) => v.len(),
            Cells::F64(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn bytes(&self) -> usize {
        match self {
            Cells::F32(v) => v.len() * 4,
            Cells::F64(v) => v.len() * 8,
        }
    }

    /// The value of cell `i`, row-major.
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Cells::F32(v) => v[i] as f64,
            Cells::F64(v) => v[i],
        }
    }
}

/// Whether a cell's value is the DEM's declared nodata (or NaN). A huge
/// nodata value (a float maximum) matches within its float precision.
pub fn is_nodata(v: f64, nodata: Option<f64>) -> bool {
    v.is_nan() || nodata.is_some_and(|nd| v == nd || (nd.abs() > 1e30 && (v - nd).abs() <= nd.abs() * 1e-6))
}

/// Tiles of cells keyed by tile column and row.
#[derive(Debug, Clone)]
pub struct TiledGrid {
    pub geometry: GridGeometry,
    pub nodata: Option<f64>,
    pub tile: usize,
    /// Keyed with Fx's hash, not SipHash: a profile point looks up its
    /// tile, and the keys are the grid's own.
    tiles: FxHashMap<(usize, usize), Arc<Cells>>,
}

impl TiledGrid {
    pub fn new(geometry: GridGeometry, nodata: Option<f64>, tile: usize) -> TiledGrid {
        assert!(geometry.cols >= 2 && geometry.rows >= 2, "a terrain grid needs at least 2 x 2 cells");
        TiledGrid { geometry, nodata, tile, tiles: FxHashMap::default() }
    }

    /// Tiles that interpolation at these positions reads, in order, each
    /// once; positions off the grid need none.
    pub fn tiles_needed(&self, points: impl IntoIterator<Item = Coord<f64>>) -> Vec<(usize, usize)> {
        let mut keys = Vec::new();
        for p in points {
            if let Some(st) = self.geometry.stencil(p) {
                for (c, r) in [(st.col, st.row), (st.col + 1, st.row), (st.col, st.row + 1), (st.col + 1, st.row + 1)] {
                    keys.push((c / self.tile, r / self.tile));
                }
            }
        }
        keys.sort_unstable();
        keys.dedup();
        keys
    }

    /// The cell window (col, row, width, height) of a tile, clipped to the grid.
    pub fn tile_window(&self, key: (usize, usize)) -> (usize, usize, usize, usize) {
        let (c0, r0) = (key.0 * self.tile, key.1 * self.tile);
        let w = self.tile.min(self.geometry.cols - c0);
        let h = self.tile.min(self.geometry.rows - r0);
        (c0, r0, w, h)
    }

    pub fn has_tile(&self, key: (usize, usize)) -> bool {
        self.tiles.contains_key(&key)
    }

    /// Stores a tile's cells, row-major over its window.
    pub fn insert_tile(&mut self, key: (usize, usize), cells: Vec<f64>) {
        self.insert_shared(key, Arc::new(Cells::F64(cells)));
    }

    /// As `insert_tile`, a tile other grids may hold too.
    pub fn insert_shared(&mut self, key: (usize, usize), cells: Arc<Cells>) {
        let (_, _, w, h) = self.tile_window(key);
        assert_eq!(cells.len(), w * h, "tile {key:?} has the wrong number of cells");
        self.tiles.insert(key, cells);
    }

    /// A grid held whole in one tile set, for tests and small rasters.
    pub fn from_cells(geometry: GridGeometry, nodata: Option<f64>, cells: &[f64]) -> TiledGrid {
        assert_eq!(cells.len(), geometry.cols * geometry.rows);
        let tile = geometry.cols.max(geometry.rows);
        let mut g = TiledGrid::new(geometry, nodata, tile);
        g.insert_tile((0, 0), cells.to_vec());
        g
    }

    fn cell(&self, col: usize, row: usize) -> Result<f64, SampleError> {
        self.in_tile((col / self.tile, row / self.tile))(col, row)
    }

    /// The cells of tile `key`, looked up once, as `cell` reads them.
    fn in_tile(&self, key: (usize, usize)) -> impl Fn(usize, usize) -> Result<f64, SampleError> + '_ {
        let (c0, r0, w, _) = self.tile_window(key);
        let tile = self.tiles.get(&key).expect("tile was loaded before sampling");
        move |col, row| self.checked(tile.get((row - r0) * w + (col - c0)), col, row)
    }

    /// A cell's value, or why it cannot be used.
    fn checked(&self, v: f64, col: usize, row: usize) -> Result<f64, SampleError> {
        if is_nodata(v, self.nodata) {
            Err(SampleError::NoData)
        } else if !crate::science::profile::plausible_elevation(v) {
            Err(SampleError::Implausible { value: v, cell: self.geometry.cell_centre(col, row) })
        } else {
            Ok(v)
        }
    }
}

impl Elevation for TiledGrid {
    fn elevation(&self, at: Coord<f64>) -> Result<f64, SampleError> {
        let st = self.geometry.stencil(at).ok_or(SampleError::OffTerrain)?;
        let key = (st.col / self.tile, st.row / self.tile);
        let (z00, z10, z01, z11) = if ((st.col + 1) / self.tile, (st.row + 1) / self.tile) == key {
            // The four cells in one tile (all but a tile's last row and
            // column): the tile is looked up once.
            let at = self.in_tile(key);
            (at(st.col, st.row)?, at(st.col + 1, st.row)?, at(st.col, st.row + 1)?, at(st.col + 1, st.row + 1)?)
        } else {
            (
                self.cell(st.col, st.row)?,
                self.cell(st.col + 1, st.row)?,
                self.cell(st.col, st.row + 1)?,
                self.cell(st.col + 1, st.row + 1)?,
            )
        };
        let top = z00 + st.tx * (z10 - z00);
        let bottom = z01 + st.tx * (z11 - z01);
        Ok(top + st.ty * (bottom - top))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> GridGeometry {
        GridGeometry { origin_x: 100.0, origin_y: 200.0, cell_x: 10.0, cell_y: -10.0, cols: 4, rows: 3 }
    }

    #[test]
    fn bilinear_reproduces_a_plane_between_cell_centres() {
        // z = 2 x + 3 y at cell centres.
        let g = geom();
        let mut cells = vec![];
        for r in 0..3 {
            for c in 0..4 {
                let x = 100.0 + 10.0 * (c as f64 + 0.5);
                let y = 200.0 - 10.0 * (r as f64 + 0.5);
                cells.push(2.0 * x + 3.0 * y);
            }
        }
        let grid = TiledGrid::from_cells(g, None, &cells);
        let z = grid.elevation(Coord { x: 123.0, y: 181.0 }).unwrap();
        assert!((z - (2.0 * 123.0 + 3.0 * 181.0)).abs() < 1e-9);
        assert_eq!(grid.elevation(Coord { x: 99.0, y: 181.0 }), Err(SampleError::OffTerrain));
    }

    #[test]
    fn nodata_next_to_a_position_is_reported() {
        let mut cells = vec![1.0; 12];
        cells[5] = -9999.0;
        let grid = TiledGrid::from_cells(geom(), Some(-9999.0), &cells);
        assert_eq!(grid.elevation(Coord { x: 118.0, y: 182.0 }), Err(SampleError::NoData));
        assert_eq!(grid.elevation(Coord { x: 136.0, y: 172.0 }).ok(), Some(1.0));
    }

    #[test]
    fn tiles_needed_cover_the_stencil() {
        let g = GridGeometry { cols: 10, rows: 10, ..geom() };
        let grid = TiledGrid::new(g, None, 4);
        // Cell-centre position between cols 3 and 4: tiles 0 and 1.
        let need = grid.tiles_needed([Coord { x: 100.0 + 40.0, y: 200.0 - 5.0 }]);
        assert_eq!(need.into_iter().collect::<Vec<_>>(), vec![(0, 0), (1, 0)]);
    }
}
