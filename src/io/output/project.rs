//! The QGIS project of a run, `runout.qgs`: the DEM as a hillshade over the
//! DEM, the run's layers from runout.gpkg in groups with their styles, and
//! a print layout whose atlas gives one A4 landscape page per path (map,
//! long-profile plot, the scenarios' table, scale bar, north arrow, legend).
//! Every source is relative to the project, so the folder can be moved.

use crate::io::output::layer::{Geometry, Layer, ZONES_GROUP};
use crate::io::output::options::OutputOptions;
use crate::io::output::style::{self, xml, Style};
use crate::science::analysis::ZoneConfig;
use std::fmt::Write;
use std::path::{Component, Path, PathBuf};

/// What the project shows: the run folder's layers that were written, the
/// DEM and its CRS.
pub struct ProjectInput<'a> {
    /// The DEM as the project should find it (relative to the run folder
    /// where it can be).
    pub dem_source: String,
    pub crs_wkt: &'a str,
    /// Layers of runout.gpkg that exist in this run, by name.
    pub layers: &'a [&'a str],
    pub opts: &'a OutputOptions,
    pub zones: &'a ZoneConfig,
    /// The run's title: the job's name or the model.
    pub title: &'a str,
}

/// A VRT's text with each absolute `SourceFilename` made relative to the
/// folder `base` it will be in (as `relative_source` does), so that the run
/// folder and the tiles can be moved together.
pub fn relative_vrt(vrt: &[u8], base: &Path) -> Vec<u8> {
    let text = String::from_utf8_lossy(vrt);
    let (open, close) = ("<SourceFilename relativeToVRT=\"0\">", "</SourceFilename>");
    let mut out = String::with_capacity(text.len());
    let mut rest: &str = &text;
    while let Some(i) = rest.find(open) {
        let after = &rest[i + open.len()..];
        let Some(j) = after.find(close) else { break };
        let rel = relative_source(&unescape(&after[..j]), base);
        let relative = !Path::new(&rel).is_absolute() && !rel.starts_with("/vsi");
        out.push_str(&rest[..i]);
        out.push_str(if relative { "<SourceFilename relativeToVRT=\"1\">" } else { open });
        out.push_str(&xml(if relative { rel.trim_start_matches("./") } else { &rel }));
        rest = &after[j..];
    }
    out.push_str(rest);
    out.into_bytes()
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// `target` as seen from the folder `base`: relative where both are on the
/// same file system tree, else `target` unchanged (a /vsi path, say).
pub fn relative_source(target: &str, base: &Path) -> String {
    if target.starts_with("/vsi") {
        return target.to_string();
    }
    let (Ok(t), Ok(b)) = (std::fs::canonicalize(target), std::fs::canonicalize(base)) else {
        return target.to_string();
    };
    let (tc, bc): (Vec<Component>, Vec<Component>) = (t.components().collect(), b.components().collect());
    let common = tc.iter().zip(&bc).take_while(|(a, b)| a == b).count();
    let mut rel = PathBuf::from(".");
    for _ in common..bc.len() {
        rel.push("..");
    }
    for c in &tc[common..] {
        rel.push(c);
    }
    rel.to_string_lossy().into_owned()
}

/// The layers this run has, in tree order.
fn layers(input: &ProjectInput) -> Vec<Layer> {
    Layer::ALL.into_iter().filter(|l| l.from_dem() || input.layers.contains(&l.name())).collect()
}

/// A layer's id in the project: QGIS gives a new id to a layer whose id is
/// a bare word, so ids carry a prefix.
pub fn id(name: &str) -> String {
    format!("runout_{name}")
}

fn checked(on: bool) -> &'static str {
    if on {
        "Qt::Checked"
    } else {
        "Qt::Unchecked"
    }
}

fn source(layer: Layer, input: &ProjectInput) -> (String, &'static str) {
    if layer.from_dem() {
        (input.dem_source.clone(), "gdal")
    } else {
        (format!("./runout.gpkg|layername={}", layer.name()), "ogr")
    }
}

/// Is `layer` shown when the project opens: the envelope's lines only
/// where it has no polygons.
fn shown(layer: Layer, input: &ProjectInput) -> bool {
    let polygons = input.layers.contains(&Layer::PressureEnvelopePolygons.name());
    match layer {
        Layer::PressureEnvelope => !polygons,
        _ => layer.shown(),
    }
}

fn layer_tree(input: &ProjectInput, list: &[Layer]) -> String {
    let mut out = String::from("  <layer-tree-group>\n");
    let mut group = "";
    for l in list {
        if l.group() != group {
            if !group.is_empty() {
                out.push_str("    </layer-tree-group>\n");
            }
            group = l.group();
            let expanded = if group == ZONES_GROUP || group == Layer::Hillshade.group() { "0" } else { "1" };
            let _ = writeln!(
                out,
                "    <layer-tree-group name=\"{group}\" checked=\"Qt::Checked\" expanded=\"{expanded}\">"
            );
        }
        let (src, provider) = source(*l, input);
        let _ = writeln!(
            out,
            "      <layer-tree-layer id=\"{}\" name=\"{}\" source=\"{}\" providerKey=\"{provider}\" checked=\"{}\" expanded=\"{}\"/>",
            id(l.name()),
            xml(l.title()),
            xml(&src),
            checked(shown(*l, input)),
            (l.group() != ZONES_GROUP) as u8
        );
    }
    out.push_str("    </layer-tree-group>\n  </layer-tree-group>\n");
    out
}

fn srs(wkt: &str) -> String {
    format!("<srs><spatialrefsys nativeFormat=\"Wkt\"><wkt>{}</wkt></spatialrefsys></srs>", xml(wkt))
}

fn geometry_of(layer: Layer) -> (&'static str, &'static str) {
    match layer.geometry() {
        Geometry::Point => ("Point", "Point"),
        Geometry::None | Geometry::Raster => ("No geometry", "NoGeometry"),
        Geometry::Polygon => ("Polygon", "MultiPolygon"),
        Geometry::Line => ("Line", "LineString"),
    }
}

fn map_layer(l: Layer, input: &ProjectInput) -> String {
    let (src, provider) = source(l, input);
    let head = |kind: &str, extra: &str| {
        format!(
            "    <maplayer type=\"{kind}\"{extra}>\n      <id>{}</id>\n      <datasource>{}</datasource>\n      <layername>{}</layername>\n      {}\n      <provider encoding=\"UTF-8\">{provider}</provider>\n",
            id(l.name()),
            xml(&src),
            xml(l.title()),
            srs(input.crs_wkt)
        )
    };
    match l {
        // Multiplied over the DEM below it, the shading shows the relief.
        Layer::Hillshade => head("raster", "")
            + "      <pipe>\n        <rasterrenderer type=\"hillshade\" band=\"1\" opacity=\"1\" alphaBand=\"-1\" azimuth=\"315\" angle=\"45\" zfactor=\"1\" multidirection=\"1\"/>\n        <brightnesscontrast brightness=\"0\" contrast=\"0\" gamma=\"1\"/>\n      </pipe>\n      <blendMode>13</blendMode>\n    </maplayer>\n",
        Layer::Elevation => head("raster", "")
            + "      <pipe>\n        <rasterrenderer type=\"singlebandgray\" grayBand=\"1\" gradient=\"BlackToWhite\" opacity=\"0.35\" alphaBand=\"-1\">\n          <contrastEnhancement><algorithm>StretchToMinimumMaximum</algorithm></contrastEnhancement>\n        </rasterrenderer>\n      </pipe>\n      <blendMode>0</blendMode>\n    </maplayer>\n",
        _ => {
            let name = l.name();
            let (geometry, wkb) = geometry_of(l);
            let st: Style = style::style(name, input.opts, input.zones).unwrap_or(Style { renderer: String::new(), labeling: String::new() });
            let extra = format!(" geometry=\"{geometry}\" wkbType=\"{wkb}\" labelsEnabled=\"{}\"", st.labels_enabled() as u8);
            let opacity = if name.ends_with("polygons") { "0.7" } else { "1" };
            head("vector", &extra)
                + &st.renderer
                + &st.labeling
                + &format!("      <layerOpacity>{opacity}</layerOpacity>\n    </maplayer>\n")
        }
    }
}

/// One layout item's common attributes: position and size in mm.
fn item(kind: u32, uuid: &str, (x, y): (f64, f64), (w, h): (f64, f64), z: u32, attrs: &str, body: &str) -> String {
    // No frame unless the item's own attributes ask for one: an attribute
    // twice is not XML.
    let frame = if attrs.contains(" frame=\"") { "" } else { " frame=\"false\"" };
    format!(
        "      <LayoutItem type=\"{kind}\" uuid=\"{{{uuid}}}\" templateUuid=\"{{{uuid}}}\" id=\"{uuid}\" position=\"{x},{y},mm\" positionOnPage=\"{x},{y},mm\" size=\"{w},{h},mm\" zValue=\"{z}\" visibility=\"1\"{frame} background=\"false\" referencePoint=\"0\" positionLock=\"false\" opacity=\"1\"{attrs}>\n{body}      </LayoutItem>\n"
    )
}

/// Item types of QgsLayoutItemRegistry.
const PAGE: u32 = 65638;
const MAP: u32 = 65639;
const PICTURE: u32 = 65640;
const LABEL: u32 = 65641;
const LEGEND: u32 = 65642;
const SCALEBAR: u32 = 65646;
const FRAME: u32 = 65647;
const ATTRIBUTE_TABLE: u32 = 65649;

const MAP_UUID: &str = "runout-map";

fn label(uuid: &str, at: (f64, f64), size: (f64, f64), text: &str, font: &str) -> String {
    item(
        LABEL,
        uuid,
        at,
        size,
        3,
        &format!(" labelText=\"{}\" halign=\"1\" valign=\"128\" marginX=\"0\" marginY=\"0\" htmlState=\"0\"", xml(text)),
        &format!("        <LabelFont description=\"{font}\" style=\"\"/>\n        <FontColor red=\"35\" green=\"35\" blue=\"35\" alpha=\"255\"/>\n"),
    )
}

fn data_defined(name: &str, expression: &str) -> String {
    format!(
        "        <LayoutObject>\n          <dataDefinedProperties>\n            <Option type=\"Map\">\n              <Option name=\"name\" type=\"QString\" value=\"\"/>\n              <Option name=\"properties\" type=\"Map\">\n                <Option name=\"{name}\" type=\"Map\">\n                  <Option name=\"active\" type=\"bool\" value=\"true\"/>\n                  <Option name=\"expression\" type=\"QString\" value=\"{}\"/>\n                  <Option name=\"type\" type=\"int\" value=\"3\"/>\n                </Option>\n              </Option>\n              <Option name=\"type\" type=\"QString\" value=\"collection\"/>\n            </Option>\n          </dataDefinedProperties>\n        </LayoutObject>\n",
        xml(expression)
    )
}

/// The columns of the atlas page's table, from the `runout` table: (field,
/// heading).
const TABLE_COLUMNS: [(&str, &str, f64); 7] = [
    ("\"scenario\"", "scenario", 13.0),
    // The reason alone, without the scenario's name and the advice.
    ("CASE WHEN \"status\" = 'ok' THEN 'ok' ELSE array_get(string_to_array(\"status\", ': '), 1) END", "status", 37.0),
    ("format_number(\"alpha_deg\", 1)", "alpha (°)", 10.0),
    ("format_number(\"x_runout_m\", 0)", "run-out x (m)", 14.0),
    ("format_number(\"dx_m\", 0)", "past β (m)", 12.0),
    ("format_number(\"umax_ms\", 1)", "u max (m/s)", 12.0),
    ("format_number(\"pmax_kpa\", 0)", "p max (kPa)", 12.0),
];

fn layout(input: &ProjectInput, list: &[Layer]) -> String {
    let mut items = String::new();
    let sans = |size: u32, weight: u32| format!("DejaVu Sans,{size},-1,5,{weight},0,0,0,0,0");
    // The page: A4 landscape.
    let page = item(PAGE, "runout-page", (0.0, 0.0), (297.0, 210.0), 0, "", "");
    let title = "[% \"name\" %] ([% \"path_id\" %]): run-out and hazard zones";
    items += &label("runout-title", (10.0, 6.0), (277.0, 9.0), title, &sans(16, 75));
    items += &label("runout-subtitle", (10.0, 14.0), (277.0, 5.0), input.title, &sans(9, 50));
    // The map follows the atlas: zoomed to each path with a margin.
    items += &item(
        MAP,
        MAP_UUID,
        (10.0, 21.0),
        (160.0, 168.0),
        1,
        " drawCanvasItems=\"true\" keepLayerSet=\"false\" followPreset=\"false\" mapRotation=\"0\" frame=\"true\"",
        "        <Extent xmin=\"0\" ymin=\"0\" xmax=\"1\" ymax=\"1\"/>\n        <LayerSet/>\n        <AtlasMap atlasDriven=\"1\" scalingMode=\"2\" margin=\"0.15\"/>\n",
    );
    items += &item(
        PICTURE,
        "runout-north",
        (155.0, 24.0),
        (12.0, 12.0),
        4,
        &format!(" file=\":/images/north_arrows/layout_default_north_arrow.svg\" mode=\"0\" resizeMode=\"0\" mapUuid=\"{{{MAP_UUID}}}\" northMode=\"0\" northOffset=\"0\" pictureRotation=\"0\" anchorPoint=\"4\""),
        "",
    );
    items += &item(
        SCALEBAR,
        "runout-scale",
        (12.0, 191.0),
        (70.0, 12.0),
        4,
        &format!(" mapUuid=\"{{{MAP_UUID}}}\" style=\"Single Box\" unitType=\"meters\" unitLabel=\"m\" numSegments=\"2\" numSegmentsLeft=\"0\" numMapUnitsPerScaleBarUnit=\"1\" segmentSizeMode=\"1\" minBarWidth=\"30\" maxBarWidth=\"60\" height=\"2\" labelBarSpace=\"1.5\" boxContentSpace=\"1\" alignment=\"0\""),
        "        <text-style fontFamily=\"DejaVu Sans\" fontSize=\"8\" fontSizeUnit=\"Point\" textColor=\"35,35,35,255\"/>\n",
    );
    // The long-profile plot of the atlas path.
    items += &item(
        PICTURE,
        "runout-plot",
        (176.0, 21.0),
        (112.0, 80.0),
        2,
        " file=\"\" mode=\"2\" resizeMode=\"0\" anchorPoint=\"0\" frame=\"true\"",
        &data_defined("dataDefinedSource", "@project_folder || '/' || \"plot\""),
    );
    let beta = "[% CASE WHEN \"status\" <> 'ok' THEN 'failed: ' || \"status\" ELSE 'beta point ' || format_number(\"beta_deg\", 1) || '° at x = ' || format_number(\"x_beta_m\", 0) || ' m, z = ' || format_number(\"z_beta_m\", 0) || ' m; ' || \"runouts_ok\" || ' of ' || (\"runouts_ok\" + \"runouts_failed\") || ' scenarios complete' END %]";
    items += &label("runout-beta", (176.0, 103.0), (112.0, 9.0), beta, &sans(8, 50));
    // The scenarios of the atlas path, from the `runout` table.
    let columns: String = TABLE_COLUMNS
        .iter()
        .map(|(f, h, w)| format!("          <column attribute=\"{}\" heading=\"{}\" hAlignment=\"1\" vAlignment=\"128\" width=\"{w}\" sortByRank=\"0\" sortOrder=\"0\"/>\n", xml(f), xml(h)))
        .collect();
    let filter = xml("\"path_id\" = attribute(@atlas_feature, 'path_id')");
    let runout = id(Layer::Runout.name());
    let table = format!(
        "    <LayoutMultiFrame type=\"{ATTRIBUTE_TABLE}\" uuid=\"{{runout-table}}\" templateUuid=\"{{runout-table}}\" source=\"0\" vectorLayer=\"{runout}\" vectorLayerName=\"runout\" vectorLayerSource=\"./runout.gpkg|layername=runout\" vectorLayerProvider=\"ogr\" filterFeatures=\"true\" featureFilter=\"{filter}\" maxFeatures=\"30\" showGrid=\"1\" gridStrokeWidth=\"0.2\" cellMargin=\"1\" resizeMode=\"0\" emptyTableMode=\"0\" headerMode=\"0\" wrapBehavior=\"1\" showEmptyRows=\"0\">\n        <childFrame uuid=\"{{runout-table-frame}}\" templateUuid=\"{{runout-table-frame}}\"/>\n        <headerTextFormat><text-style fontFamily=\"DejaVu Sans\" fontSize=\"6.5\" fontWeight=\"75\" textColor=\"0,0,0,255\"/></headerTextFormat>\n        <contentTextFormat><text-style fontFamily=\"DejaVu Sans\" fontSize=\"6.5\" textColor=\"0,0,0,255\"/></contentTextFormat>\n        <displayColumns>\n{columns}        </displayColumns>\n    </LayoutMultiFrame>\n"
    );
    items += &item(
        FRAME,
        "runout-table-frame",
        (176.0, 113.0),
        (112.0, 40.0),
        5,
        " multiFrame=\"{runout-table}\" multiFrameTemplateUuid=\"{runout-table}\" sectionX=\"0\" sectionY=\"0\" sectionWidth=\"112\" sectionHeight=\"40\" hidePageIfEmpty=\"0\" hideBackgroundIfEmpty=\"0\"",
        "",
    );
    // The legend: the layers shown, as the map filters them.
    let legend_layers: String = list
        .iter()
        .filter(|l| shown(**l, input) && !l.from_dem())
        .map(|l| format!("          <layer-tree-layer id=\"{}\" name=\"{}\" providerKey=\"ogr\" checked=\"Qt::Checked\" expanded=\"1\"/>\n", id(l.name()), xml(l.title())))
        .collect();
    items += &item(
        LEGEND,
        "runout-legend",
        (176.0, 155.0),
        (112.0, 48.0),
        5,
        &format!(" map_uuid=\"{{{MAP_UUID}}}\" title=\"\" columnCount=\"2\" splitLayer=\"1\" equalColumnWidth=\"0\" symbolWidth=\"6\" symbolHeight=\"3\" resizeToContents=\"0\" legendFilterByMap=\"1\" legendFilterByAtlas=\"1\" wrapChar=\"\" columnSpace=\"3\""),
        &format!("        <styles>\n          <style name=\"title\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"group\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"subgroup\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"symbol\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"symbolLabel\" marginTop=\"1\" marginLeft=\"1.5\"><styleFont description=\"{}\" style=\"\"/></style>\n        </styles>\n        <layer-tree-group>\n{legend_layers}        </layer-tree-group>\n", sans(9, 75), sans(8, 75), sans(7, 75), sans(7, 50), sans(7, 50)),
    );
    let paths = id(Layer::Paths.name());
    format!(
        "  <Layouts>\n    <Layout name=\"Atlas of paths\" units=\"mm\" printResolution=\"300\" worldFileMap=\"\">\n      <PageCollection>\n{page}      </PageCollection>\n{items}{table}      <Atlas enabled=\"1\" coverageLayer=\"{paths}\" coverageLayerName=\"paths\" coverageLayerSource=\"./runout.gpkg|layername=paths\" coverageLayerProvider=\"ogr\" hideCoverage=\"0\" pageNameExpression=\"&quot;name&quot;\" filenamePattern=\"'runout_' || &quot;path_id&quot;\" sortFeatures=\"0\" filterFeatures=\"0\"/>\n    </Layout>\n  </Layouts>\n"
    )
}

/// The project's XML.
pub fn project(input: &ProjectInput) -> String {
    let list = layers(input);
    let maplayers: String = list.iter().map(|l| map_layer(*l, input)).collect();
    format!(
        "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n<qgis version=\"3.22.0\" projectname=\"{title}\">\n  <homePath path=\"\"/>\n  <title>{title}</title>\n  <projectCrs>\n    <spatialrefsys nativeFormat=\"Wkt\"><wkt>{wkt}</wkt></spatialrefsys>\n  </projectCrs>\n{tree}  <projectlayers>\n{maplayers}  </projectlayers>\n  <properties>\n    <Paths>\n      <Absolute type=\"bool\">false</Absolute>\n    </Paths>\n  </properties>\n{layout}</qgis>\n",
        title = xml(input.title),
        wkt = xml(input.crs_wkt),
        tree = layer_tree(input, &list),
        layout = layout(input, &list),
    )
}
