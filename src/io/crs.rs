//! Coordinate reference systems, always in the traditional GIS axis order
//! (x = easting or longitude), whatever the CRS's own axis order.

use gdal::spatial_ref::{AxisMappingStrategy, CoordTransform, SpatialRef};

/// A CRS that cannot be understood, or two with no transformation between.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct CrsError(pub String);

/// Parses "EPSG:N", WKT, PROJ strings or anything `SetFromUserInput` takes.
pub fn parse(definition: &str) -> Result<SpatialRef, CrsError> {
    let srs = SpatialRef::from_definition(definition).map_err(|e| {
        // GDAL's OGR error codes say nothing a user can act on.
        let why = match &e {
            gdal::errors::GdalError::CplError { msg, .. } if !msg.trim().is_empty() => msg.trim().to_string(),
            _ => "PROJ knows no such CRS".to_string(),
        };
        CrsError(format!(
            "cannot understand the CRS '{definition}' ({why}): give it as EPSG:N, with N a code PROJ knows"
        ))
    })?;
    Ok(traditional(srs))
}

pub fn traditional(mut srs: SpatialRef) -> SpatialRef {
    srs.set_axis_mapping_strategy(AxisMappingStrategy::TraditionalGisOrder);
    srs
}

pub fn wgs84() -> SpatialRef {
    traditional(SpatialRef::from_epsg(4326).expect("EPSG:4326 is known to GDAL"))
}

pub fn transform(from: &SpatialRef, to: &SpatialRef) -> Result<CoordTransform, CrsError> {
    CoordTransform::new(from, to)
        .map_err(|e| CrsError(format!("no transformation from {} to {}: {e}", describe(from), describe(to))))
}

/// A short name for messages: "EPSG:31287 (MGI / Austria Lambert)".
pub fn describe(srs: &SpatialRef) -> String {
    let name = srs.name().unwrap_or_else(|| "unnamed CRS".into());
    match (srs.auth_name(), srs.auth_code()) {
        (Some(a), Ok(c)) => format!("{a}:{c} ({name})"),
        _ => name,
    }
}

/// Transforms x/y in place; a point that fails becomes NaN.
pub fn apply(t: &CoordTransform, xs: &mut [f64], ys: &mut [f64]) -> Result<(), String> {
    if xs.is_empty() {
        return Ok(());
    }
    t.transform_coords(xs, ys, &mut []).map_err(|e| e.to_string())?;
    if xs.iter().chain(ys.iter()).any(|v| !v.is_finite()) {
        return Err("coordinates could not be transformed".into());
    }
    Ok(())
}

/// Where a CRS is valid (its area of use, in degrees), widened by a
/// margin: a CRS used a little beyond its area is still exact, but a
/// vertex far outside it is a wrong CRS or a wrong coordinate.
pub struct Area {
    west: f64,
    east: f64,
    south: f64,
    north: f64,
    to_lonlat: CoordTransform,
}

/// Degrees by which the area of use is widened.
const AREA_MARGIN_DEG: f64 = 5.0;

impl Area {
    /// The area of use of `srs`, where GDAL knows one: its own, else its
    /// EPSG code's (a CRS read from a file's WKT carries no area, though
    /// its code names one).
    pub fn of(srs: &SpatialRef) -> Option<Area> {
        let by_code = || {
            let code = srs.auth_code().ok().filter(|_| srs.auth_name().as_deref() == Some("EPSG"))?;
            SpatialRef::from_epsg(u32::try_from(code).ok()?).ok()?.area_of_use()
        };
        let a = srs.area_of_use().or_else(by_code)?;
        let to_lonlat = CoordTransform::new(srs, &wgs84()).ok()?;
        Some(Area {
            west: a.west_lon_degree,
            east: a.east_lon_degree,
            south: a.south_lat_degree,
            north: a.north_lat_degree,
            to_lonlat,
        })
    }

    fn contains(&self, lon: f64, lat: f64) -> bool {
        let m = AREA_MARGIN_DEG;
        // Longitudes on the circle: east of `west` by at most the area's
        // width and the margin, or west of it by at most the margin, so
        // that the margin reaches across the antimeridian (UTM zone 60's
        // 174 to 180 E takes 179.9 W) as an area across it does.
        let width = (self.east - self.west).rem_euclid(360.0);
        let width = if width == 0.0 && self.east != self.west { 360.0 } else { width };
        let past_west = (lon - self.west).rem_euclid(360.0);
        let lon_ok = width + 2.0 * m >= 360.0 || past_west <= width + m || past_west >= 360.0 - m;
        lon_ok && lat >= self.south - m && lat <= self.north + m
    }

    /// Every vertex (in the CRS) inside the area.
    pub fn check(&self, coords: &[geo::Coord<f64>], crs_name: &str) -> Result<(), crate::outcome::GeometryError> {
        let mut xs: Vec<f64> = coords.iter().map(|p| p.x).collect();
        let mut ys: Vec<f64> = coords.iter().map(|p| p.y).collect();
        let ok = self.to_lonlat.transform_coords(&mut xs, &mut ys, &mut []).is_ok();
        for (k, p) in coords.iter().enumerate() {
            if !ok || !xs[k].is_finite() || !ys[k].is_finite() || !self.contains(xs[k], ys[k]) {
                return Err(crate::outcome::GeometryError::OutsideArea {
                    x: p.x,
                    y: p.y,
                    crs: crs_name.to_string(),
                    west: self.west,
                    east: self.east,
                    south: self.south,
                    north: self.north,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod area_tests {
    use super::*;

    /// UTM zone 60N is valid from 174 to 180 E: with the 5-degree margin a
    /// vertex at 176 W (184 E) is in, at 174 W (186 E) out, and so is one
    /// at 168 E on the other side.
    #[test]
    fn the_margin_reaches_across_the_antimeridian() {
        let area = Area::of(&parse("EPSG:32660").unwrap()).unwrap();
        assert!(area.contains(177.0, 60.0) && area.contains(-179.9, 60.0) && area.contains(-176.0, 60.0));
        assert!(!area.contains(-174.0, 60.0) && !area.contains(168.0, 60.0));
        assert!(!area.contains(177.0, -10.0), "zone 60N ends 5 degrees south of the equator");
    }
}
