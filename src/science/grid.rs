//! Terrain cells and bilinear interpolation between cell centres: the
//! raster's geometry, a cell's value checked for use, and the terrain of
//! one plain grid of cells ([`Grid`]). Which cells are held, and for how
//! long, is the reader's (`io::input::tiles`).

use crate::science::profile::{Elevation, SampleError};
use geo::Coord;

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

/// The four cells around a position: (col, row) to (col + 1, row + 1),
/// and the weights of the far ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stencil {
    pub col: usize,
    pub row: usize,
    pub tx: f64,
    pub ty: f64,
}

impl Stencil {
    /// The value at the stencil's position from its four cells' values:
    /// (col, row), (col + 1, row), (col, row + 1), (col + 1, row + 1).
    #[inline]
    pub fn bilinear(&self, z00: f64, z10: f64, z01: f64, z11: f64) -> f64 {
        let top = z00 + self.tx * (z10 - z00);
        let bottom = z01 + self.tx * (z11 - z01);
        top + self.ty * (bottom - top)
    }
}

impl GridGeometry {
    /// The stencil of a position; None off the grid.
    #[inline]
    pub fn stencil(&self, at: Coord<f64>) -> Option<Stencil> {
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

/// A cell's value where it can be used as terrain, or why not: the DEM's
/// nodata, or an elevation no terrain has (`profile::plausible_elevation`).
#[inline]
pub fn usable_cell(
    v: f64,
    nodata: Option<f64>,
    geometry: &GridGeometry,
    col: usize,
    row: usize,
) -> Result<f64, SampleError> {
    if is_nodata(v, nodata) {
        Err(SampleError::NoData)
    } else if !crate::science::profile::plausible_elevation(v) {
        Err(SampleError::Implausible { value: v, cell: geometry.cell_centre(col, row) })
    } else {
        Ok(v)
    }
}

/// A whole grid of cells, row-major: the terrain of a small raster, and of
/// the tests.
///
/// ```
/// use geo::Coord;
/// use runout::science::grid::{Grid, GridGeometry};
/// use runout::science::profile::Elevation;
/// // 2 x 2 cells of 10 m: 100 and 110 in the top row, 120 and 130 below.
/// let g = GridGeometry { origin_x: 0.0, origin_y: 20.0, cell_x: 10.0, cell_y: -10.0, cols: 2, rows: 2 };
/// let grid = Grid::new(g, None, vec![100.0, 110.0, 120.0, 130.0]);
/// // Half way between the four cell centres: their mean.
/// assert_eq!(grid.elevation(Coord { x: 10.0, y: 10.0 }), Ok(115.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub geometry: GridGeometry,
    pub nodata: Option<f64>,
    cells: Cells,
}

impl Grid {
    pub fn new(geometry: GridGeometry, nodata: Option<f64>, cells: Vec<f64>) -> Grid {
        assert!(geometry.cols >= 2 && geometry.rows >= 2, "a terrain grid needs at least 2 x 2 cells");
        assert_eq!(cells.len(), geometry.cols * geometry.rows, "a grid's cells are its cols x rows");
        Grid { geometry, nodata, cells: Cells::F64(cells) }
    }

    fn cell(&self, col: usize, row: usize) -> Result<f64, SampleError> {
        usable_cell(self.cells.get(row * self.geometry.cols + col), self.nodata, &self.geometry, col, row)
    }
}

impl Elevation for Grid {
    fn elevation(&self, at: Coord<f64>) -> Result<f64, SampleError> {
        let st = self.geometry.stencil(at).ok_or(SampleError::OffTerrain)?;
        Ok(st.bilinear(
            self.cell(st.col, st.row)?,
            self.cell(st.col + 1, st.row)?,
            self.cell(st.col, st.row + 1)?,
            self.cell(st.col + 1, st.row + 1)?,
        ))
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
        let grid = Grid::new(g, None, cells);
        let z = grid.elevation(Coord { x: 123.0, y: 181.0 }).unwrap();
        assert!((z - (2.0 * 123.0 + 3.0 * 181.0)).abs() < 1e-9);
        assert_eq!(grid.elevation(Coord { x: 99.0, y: 181.0 }), Err(SampleError::OffTerrain));
    }

    #[test]
    fn nodata_next_to_a_position_is_reported() {
        let mut cells = vec![1.0; 12];
        cells[5] = -9999.0;
        let grid = Grid::new(geom(), Some(-9999.0), cells);
        assert_eq!(grid.elevation(Coord { x: 118.0, y: 182.0 }), Err(SampleError::NoData));
        assert_eq!(grid.elevation(Coord { x: 136.0, y: 172.0 }).ok(), Some(1.0));
    }
}
