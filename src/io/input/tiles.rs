//! The DEM's cells as a reader holds them: square tiles, loaded only where
//! a path needs them and shared between the grids of several paths (the
//! run's tile cache hands them out, `dem::TileCache`), interpolated as the
//! science's grid is (`science::grid`).

use crate::science::grid::{usable_cell, Cells, GridGeometry};
use crate::science::profile::{Elevation, SampleError};
use geo::Coord;
use rustc_hash::FxHashMap;
use std::sync::Arc;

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
        usable_cell(v, self.nodata, &self.geometry, col, row)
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
        Ok(st.bilinear(z00, z10, z01, z11))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::grid::Grid;

    fn geom() -> GridGeometry {
        GridGeometry { origin_x: 100.0, origin_y: 200.0, cell_x: 10.0, cell_y: -10.0, cols: 10, rows: 10 }
    }

    #[test]
    fn tiles_needed_cover_the_stencil() {
        let grid = TiledGrid::new(geom(), None, 4);
        // Cell-centre position between cols 3 and 4: tiles 0 and 1.
        let need = grid.tiles_needed([Coord { x: 100.0 + 40.0, y: 200.0 - 5.0 }]);
        assert_eq!(need.into_iter().collect::<Vec<_>>(), vec![(0, 0), (1, 0)]);
    }

    /// Tiled, the terrain is the plain grid's, bit for bit, within tiles
    /// and across their edges; a nodata cell is found in either.
    #[test]
    fn tiles_give_the_plain_grids_terrain() {
        let g = geom();
        let mut cells: Vec<f64> = (0..100).map(|i| 1000.0 + (i as f64 * 0.37).sin() * 50.0 + i as f64).collect();
        cells[57] = -9999.0;
        let plain = Grid::new(g, Some(-9999.0), cells.clone());
        let mut tiled = TiledGrid::new(g, Some(-9999.0), 4);
        for key in tiled.tiles_needed((0..100).map(|i| g.cell_centre(i % 10, i / 10))) {
            let (c0, r0, w, h) = tiled.tile_window(key);
            let tile: Vec<f64> =
                (0..h).flat_map(|r| (0..w).map(move |c| (c0 + c, r0 + r))).map(|(c, r)| cells[r * 10 + c]).collect();
            tiled.insert_tile(key, tile);
        }
        for i in 0..=200 {
            for j in 0..=200 {
                let at = Coord { x: 100.0 + i as f64 * 0.5, y: 200.0 - j as f64 * 0.5 };
                assert_eq!(tiled.elevation(at), plain.elevation(at), "{at:?}");
            }
        }
    }
}
