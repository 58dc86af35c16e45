//! The terrain under the map: the DEM in pale hypsometric colours over its
//! elevation range, with its hillshade multiplied over them, both resampled
//! smoothly when a page zooms in past the DEM's cells (nearest-neighbour
//! cells stripe a hillshade at print resolution).

/// QGIS's blend mode "multiply" (QgsPainting::BlendMode): the shading
/// darkens the colours below it and leaves white white.
const MULTIPLY: u8 = 6;

/// The shading at part strength: steep shaded slopes stay readable under
/// the hazard colours.
const SHADE_OPACITY: f64 = 0.6;

/// Where the colours' range is unknown (GDAL could not tell it).
const FALLBACK_RANGE: (f64, f64) = (0.0, 4000.0);

/// Pale colours from the range's bottom to its top: valley green, tan,
/// light brown, near white.
const STOPS: [(f64, &str); 4] = [(0.0, "#dfe8c9"), (0.35, "#ece3bd"), (0.7, "#dccbb0"), (1.0, "#f6f4f0")];

/// Smooth resampling when zoomed in or out; the renderer is asked for
/// cells at up to twice the DEM's resolution.
const RESAMPLER: &str =
    "        <rasterresampler zoomedInResampler=\"bilinear\" zoomedOutResampler=\"bilinear\" maxOversampling=\"2\"/>\n";

/// The hillshade layer's pipe and blend mode.
pub fn hillshade() -> String {
    format!(
        "      <pipe>\n        <rasterrenderer type=\"hillshade\" band=\"1\" opacity=\"{SHADE_OPACITY}\" alphaBand=\"-1\" azimuth=\"315\" angle=\"45\" zfactor=\"1\" multidirection=\"1\"/>\n        <brightnesscontrast brightness=\"0\" contrast=\"0\" gamma=\"1\"/>\n{RESAMPLER}      </pipe>\n      <blendMode>{MULTIPLY}</blendMode>\n"
    )
}

/// The DEM layer's pipe: its colours over `range` (m).
pub fn elevation(range: Option<(f64, f64)>) -> String {
    let (lo, hi) = range.filter(|(lo, hi)| lo.is_finite() && hi.is_finite() && hi > lo).unwrap_or(FALLBACK_RANGE);
    let items: String = STOPS
        .iter()
        .map(|(t, colour)| {
            let v = lo + t * (hi - lo);
            format!("            <item alpha=\"255\" value=\"{v:.1}\" label=\"{v:.0} m\" color=\"{colour}\"/>\n")
        })
        .collect();
    format!(
        "      <pipe>\n        <rasterrenderer type=\"singlebandpseudocolor\" band=\"1\" opacity=\"1\" alphaBand=\"-1\" classificationMin=\"{lo:.1}\" classificationMax=\"{hi:.1}\">\n          <minMaxOrigin><limits>None</limits><extent>WholeRaster</extent><statAccuracy>Estimated</statAccuracy><cumulativeCutLower>0.02</cumulativeCutLower><cumulativeCutUpper>0.98</cumulativeCutUpper><stdDevFactor>2</stdDevFactor></minMaxOrigin>\n          <rastershader>\n            <colorrampshader colorRampType=\"INTERPOLATED\" classificationMode=\"1\" clip=\"0\" minimumValue=\"{lo:.1}\" maximumValue=\"{hi:.1}\" labelPrecision=\"0\">\n{items}            </colorrampshader>\n          </rastershader>\n        </rasterrenderer>\n        <brightnesscontrast brightness=\"0\" contrast=\"0\" gamma=\"1\"/>\n{RESAMPLER}      </pipe>\n      <blendMode>0</blendMode>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colours_span_the_range_given() {
        let x = elevation(Some((1000.0, 3000.0)));
        assert!(x.contains("classificationMin=\"1000.0\" classificationMax=\"3000.0\""), "{x}");
        assert!(x.contains("value=\"1700.0\"") && x.contains("value=\"3000.0\""), "{x}");
        assert!(elevation(None).contains("classificationMax=\"4000.0\""));
        assert!(elevation(Some((5.0, 5.0))).contains("classificationMax=\"4000.0\""));
        assert!(hillshade().contains("<blendMode>6</blendMode>"));
    }
}
