//! Contour lines of the DEM in a window, for the map's terrain: GDAL's
//! contour algorithm (`GDALContourGenerateEx`) on the window's cells, read
//! averaged where the window holds more cells than a map needs.

use super::dem::DemInfo;
use super::{bad_input, Input, InputError};
use gdal::raster::ResampleAlg;
use gdal::vector::{Geometry, LayerAccess, LayerOptions, OGRFieldType};
use gdal::DriverManager;
use geo::Coord;

/// One contour line: its elevation (m) and vertices in the DEM's CRS.
pub type ContourLine = (f64, Vec<Coord<f64>>);

impl DemInfo {
    /// The contour lines every `interval` metres within `window` (min x,
    /// min y, max x, max y in the DEM's CRS), from at most `max_cells`
    /// cells: the window's own, or an average of them over coarser cells
    /// where it holds more. Empty where the window misses the DEM.
    pub fn contours(
        &self,
        window: (f64, f64, f64, f64),
        interval: f64,
        max_cells: usize,
    ) -> Result<Vec<ContourLine>, InputError> {
        let g = &self.geometry;
        // The window in cells, clamped to the DEM.
        let col = |x: f64| ((x - g.origin_x) / g.cell_x).clamp(0.0, g.cols as f64);
        let row = |y: f64| ((y - g.origin_y) / g.cell_y).clamp(0.0, g.rows as f64);
        let (c0, c1) = (col(window.0).floor() as usize, col(window.2).ceil() as usize);
        let (r0, r1) = {
            let (a, b) = (row(window.1), row(window.3));
            (a.min(b).floor() as usize, a.max(b).ceil() as usize)
        };
        let (w, h) = (c1.saturating_sub(c0), r1.saturating_sub(r0));
        if w < 2 || h < 2 || !(interval > 0.0) {
            return Ok(Vec::new());
        }
        let factor = ((w * h) as f64 / max_cells.max(4) as f64).sqrt().ceil().max(1.0);
        let (bw, bh) = (((w as f64 / factor).ceil() as usize).max(2), ((h as f64 / factor).ceil() as usize).max(2));
        let failed = |what: &str, e: gdal::errors::GdalError| {
            bad_input(Input::Dem, &self.path, format!("gives no contours: {what} ({})", super::gdal_reason(&e)))
        };
        let ds = gdal::Dataset::open(self.source()).map_err(|e| failed("it cannot be opened again", e))?;
        let band = ds.rasterband(1).map_err(|e| failed("its band cannot be read", e))?;
        let mut buffer = band
            .read_as::<f64>((c0 as isize, r0 as isize), (w, h), (bw, bh), Some(ResampleAlg::Average))
            .map_err(|e| failed("its cells cannot be read", e))?;
        let (scale, offset) = self.scale_offset();
        // Nodata stays nodata, and so does a cell no terrain has (an
        // undeclared nodata value, a spike: the profiles refuse them too);
        // elevations scaled and offset as the profiles'.
        const NODATA: f64 = -1e30;
        let plausible = crate::science::profile::PLAUSIBLE_Z;
        // In place: no second copy of the cells.
        for v in buffer.data_mut() {
            *v = match *v * scale + offset {
                z if self.nodata != Some(*v) && plausible.contains(&z) => z,
                _ => NODATA,
            };
        }
        let mem = DriverManager::get_driver_by_name("MEM").map_err(|e| failed("GDAL has no MEM driver", e))?;
        let mut grid =
            mem.create_with_band_type::<f64, _>("", bw, bh, 1).map_err(|e| failed("no grid in memory", e))?;
        let (cx, cy) = (g.cell_x * w as f64 / bw as f64, g.cell_y * h as f64 / bh as f64);
        grid.set_geo_transform(&[
            g.origin_x + c0 as f64 * g.cell_x,
            cx,
            0.0,
            g.origin_y + r0 as f64 * g.cell_y,
            0.0,
            cy,
        ])
        .map_err(|e| failed("no grid in memory", e))?;
        let mut out_band = grid.rasterband(1).map_err(|e| failed("no grid in memory", e))?;
        out_band.set_no_data_value(Some(NODATA)).map_err(|e| failed("no grid in memory", e))?;
        out_band.write((0, 0), (bw, bh), &mut buffer).map_err(|e| failed("no grid in memory", e))?;
        drop(buffer);
        let mut lines = vector_in_memory().map_err(|e| failed("no layer in memory", e))?;
        let mut layer = lines
            .create_layer(LayerOptions {
                name: "contours",
                ty: gdal::vector::OGRwkbGeometryType::wkbLineString,
                ..Default::default()
            })
            .map_err(|e| failed("no layer in memory", e))?;
        layer.create_defn_fields(&[("elev", OGRFieldType::OFTReal)]).map_err(|e| failed("no layer in memory", e))?;
        let options = gdal::cpl::CslStringList::from_iter([
            format!("LEVEL_INTERVAL={interval}"),
            "ELEV_FIELD=0".to_string(),
            format!("NODATA={NODATA}"),
        ]);
        // SAFETY: the band and the layer are GDAL's own handles, alive for
        // the call; the options list outlives it; no progress callback.
        let err = unsafe {
            gdal_sys::GDALContourGenerateEx(
                out_band.c_rasterband(),
                layer.c_layer(),
                options.as_ptr(),
                None,
                std::ptr::null_mut(),
            )
        };
        if err != gdal_sys::CPLErr::CE_None {
            return Err(bad_input(Input::Dem, &self.path, "gives no contours: GDAL's contour algorithm failed"));
        }
        let mut out = Vec::new();
        for f in layer.features() {
            let z = f.field_as_double(0).ok().flatten().unwrap_or(f64::NAN);
            let Some(geom) = f.geometry() else { continue };
            let pts = vertices(geom);
            if pts.len() >= 2 && z.is_finite() {
                out.push((z, pts));
            }
        }
        Ok(out)
    }
}

/// A vector dataset in memory: GDAL 3.11 and later's MEM driver (which
/// says it has vectors), or the Memory driver of earlier ones.
fn vector_in_memory() -> Result<gdal::Dataset, gdal::errors::GdalError> {
    use gdal::Metadata;
    let mem = DriverManager::get_driver_by_name("MEM")?;
    if mem.metadata_item("DCAP_VECTOR", "").as_deref() == Some("YES") {
        mem.create_vector_only("")
    } else {
        DriverManager::get_driver_by_name("Memory")?.create_vector_only("")
    }
}

fn vertices(g: &Geometry) -> Vec<Coord<f64>> {
    let mut pts = Vec::new();
    g.get_points(&mut pts);
    pts.into_iter().map(|(x, y, _)| Coord { x, y }).collect()
}

#[cfg(test)]
mod tests {
    /// A plane rising 1 m per metre east, 100 x 50 cells of 1 m: its 10 m
    /// contours are straight north-south lines at x = origin + 10 k.
    #[test]
    fn a_planes_contours_are_its_level_lines() {
        use gdal::DriverManager;
        let path = "/vsimem/contour-plane.tif";
        {
            let drv = DriverManager::get_driver_by_name("GTiff").unwrap();
            let mut ds = drv.create_with_band_type::<f32, _>(path, 100, 50, 1).unwrap();
            ds.set_geo_transform(&[1000.0, 1.0, 0.0, 5000.0, 0.0, -1.0]).unwrap();
            ds.set_spatial_ref(&gdal::spatial_ref::SpatialRef::from_epsg(32632).unwrap()).unwrap();
            // Cell centres at x = 1000.5 + c: z = x - 1000.
            let cells: Vec<f32> = (0..50).flat_map(|_| (0..100).map(|c| c as f32 + 0.5)).collect();
            let mut b = gdal::raster::Buffer::new((100, 50), cells);
            ds.rasterband(1).unwrap().write((0, 0), (100, 50), &mut b).unwrap();
        }
        let dem = super::DemInfo::open(path, None).unwrap();
        let lines = dem.contours((1000.0, 4950.0, 1100.0, 5000.0), 10.0, 1_000_000).unwrap();
        let mut levels: Vec<f64> = lines.iter().map(|l| l.0).collect();
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        assert_eq!(levels, (1..10).map(|k| 10.0 * k as f64).collect::<Vec<_>>());
        for (z, pts) in &lines {
            for p in pts {
                assert!((p.x - (1000.0 + z)).abs() < 1e-6, "the {z} m contour at x = {}", p.x);
            }
        }
        // Read averaged over coarser cells, the same levels (a plane's
        // average is the plane).
        let coarse = dem.contours((1000.0, 4950.0, 1100.0, 5000.0), 10.0, 500).unwrap();
        for (z, pts) in &coarse {
            assert!(pts.iter().all(|p| (p.x - (1000.0 + z)).abs() < 1e-6), "coarse {z}: {pts:?}");
        }
        assert!(dem.contours((0.0, 0.0, 10.0, 10.0), 10.0, 1000).unwrap().is_empty(), "off the DEM: none");
        let _ = gdal::vsi::unlink_mem_file(path);
    }
}
