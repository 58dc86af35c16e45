//! Coordinate reference systems, always in the traditional GIS axis order
//! (x = easting or longitude), whatever the CRS's own axis order.

use super::{fatal, FatalError};
use gdal::spatial_ref::{AxisMappingStrategy, CoordTransform, SpatialRef};

/// Parses "EPSG:N", WKT, PROJ strings or anything `SetFromUserInput` takes.
pub fn parse(definition: &str) -> Result<SpatialRef, FatalError> {
    let srs = SpatialRef::from_definition(definition)
        .map_err(|e| fatal(format!("cannot understand the CRS '{definition}': {e}; give it as EPSG:N")))?;
    Ok(traditional(srs))
}

pub fn traditional(mut srs: SpatialRef) -> SpatialRef {
    srs.set_axis_mapping_strategy(AxisMappingStrategy::TraditionalGisOrder);
    srs
}

pub fn wgs84() -> SpatialRef {
    traditional(SpatialRef::from_epsg(4326).expect("EPSG:4326 is known to GDAL"))
}

pub fn transform(from: &SpatialRef, to: &SpatialRef) -> Result<CoordTransform, FatalError> {
    CoordTransform::new(from, to)
        .map_err(|e| fatal(format!("no transformation from {} to {}: {e}", describe(from), describe(to))))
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
