//! The print layout "Atlas of paths": one A4 landscape page per feature of
//! `atlas_pages`, the overview first (every path on one map, a table of
//! every path's results), then one page per path (its map framing every
//! feature of the path, its long-profile plot, its scenarios' table, or in
//! words why it failed). Every page has a scale bar and a numeric scale in
//! true metres, a north arrow, a legend, and a block that says what each
//! scenario means, which model and DEM made the run, when and with which
//! runout.

use super::input::{id, shown, spatialrefsys, ProjectInput};
use crate::io::output::layer::Layer;
use crate::io::output::style::{data_defined, xml};
use std::fmt::Write;

/// Item types of QgsLayoutItemRegistry.
const PAGE: u32 = 65638;
const MAP: u32 = 65639;
const PICTURE: u32 = 65640;
const LABEL: u32 = 65641;
const LEGEND: u32 = 65642;
const SCALEBAR: u32 = 65646;
const FRAME: u32 = 65647;
const ATTRIBUTE_TABLE: u32 = 65649;

/// The print layout's name, as QGIS lists it (and `runout atlas` asks
/// QGIS to export it).
pub const LAYOUT_NAME: &str = "Atlas of paths";
const MAP_ID: &str = "runout-map";

/// A4 landscape (mm).
const PAGE_SIZE: (f64, f64) = (297.0, 210.0);
/// The map's frame, and the column right of it (x, width).
const MAP_AT: (f64, f64) = (10.0, 21.0);
const MAP_SIZE: (f64, f64) = crate::io::output::pages::MAP_FRAME_MM;
const COLUMN: (f64, f64) = (176.0, 112.0);

/// Table cells: margin each side (mm) and grid line width (mm); a table's
/// width is its columns' widths plus these.
const CELL_MARGIN: f64 = 1.0;
const GRID: f64 = 0.2;

/// The items shown only on a path's page, and only on the overview. The
/// page's fields are read from the atlas feature by name: inside a table's
/// frame a bare "status" is the table's own.
const NOT_A_PATH_PAGE: &str = "attribute(@atlas_feature, 'kind') IS NOT 'path'";
const NOT_THE_OVERVIEW: &str = "attribute(@atlas_feature, 'kind') IS NOT 'overview'";

/// One layout item's common attributes: position and size in mm.
fn item(kind: u32, uuid: &str, (x, y): (f64, f64), (w, h): (f64, f64), z: u32, attrs: &str, body: &str) -> String {
    // No frame unless the item's own attributes ask for one: an attribute
    // twice is not XML.
    let frame = if attrs.contains(" frame=\"") { "" } else { " frame=\"false\"" };
    let background = if attrs.contains(" background=\"") { "" } else { " background=\"false\"" };
    format!(
        "      <LayoutItem type=\"{kind}\" uuid=\"{{{uuid}}}\" templateUuid=\"{{{uuid}}}\" id=\"{uuid}\" position=\"{x},{y},mm\" positionOnPage=\"{x},{y},mm\" size=\"{w},{h},mm\" zValue=\"{z}\" visibility=\"1\"{frame}{background} referencePoint=\"0\" positionLock=\"false\" opacity=\"1\"{attrs}>\n{body}      </LayoutItem>\n"
    )
}

/// A layout object's data-defined properties: (property, expression).
fn defined(properties: &[(&str, String)]) -> String {
    format!("        <LayoutObject>\n{}        </LayoutObject>\n", data_defined("dataDefinedProperties", properties))
}

/// Left out of the exported page where `expression` holds.
fn excluded_where(expression: &str) -> String {
    defined(&[("dataDefinedExcludeExports", expression.to_string())])
}

fn sans(size: f64, bold: bool) -> String {
    format!("DejaVu Sans,{size},-1,5,{},0,0,0,0,0", if bold { 75 } else { 50 })
}

/// Text for an XML attribute, its line breaks kept.
fn xml_lines(s: &str) -> String {
    xml(s).replace('\n', "&#10;")
}

fn label(uuid: &str, at: (f64, f64), size: (f64, f64), text: &str, font: &str, colour: &str, body: &str) -> String {
    item(
        LABEL,
        uuid,
        at,
        size,
        3,
        &format!(" labelText=\"{}\" halign=\"1\" valign=\"32\" marginX=\"0\" marginY=\"0\" htmlState=\"0\"", xml_lines(text)),
        &format!("{body}        <LabelFont description=\"{font}\" style=\"\"/>\n        <FontColor {colour} alpha=\"255\"/>\n"),
    )
}

const INK: &str = "red=\"35\" green=\"35\" blue=\"35\"";
const ALARM: &str = "red=\"170\" green=\"0\" blue=\"0\"";

/// A column of an attribute table: (expression, heading, width in mm).
type Column = (&'static str, &'static str, f64);

/// A scenario's status in a table cell: the reason alone, without the
/// scenario's name and the advice, a run-out past the path's end in short.
const STATUS_CELL: &str = "CASE WHEN \"status\" = 'ok' THEN 'ok' ELSE regexp_replace(regexp_replace(array_get(string_to_array(\"status\", ': '), 1), ' \\\\(.*$', ''), '^run-out lies (\\\\d+) m past the end of the path.*$', '\\\\1 m past the end') END";

/// The scenarios of a path's page, from the `runout` table.
const SCENARIO_COLUMNS: [Column; 7] = [
    // A field, not an expression: its cells take the layer's conditional
    // styles (the scenario's colour).
    ("scenario", "scenario", 12.0),
    (STATUS_CELL, "status", 28.0),
    ("format_number(\"alpha_deg\", 1)", "alpha (°)", 9.0),
    ("format_number(\"x_runout_m\", 0)", "run-out x (m)", 11.0),
    ("format_number(\"dx_m\", 0)", "past beta (m)", 10.0),
    ("format_number(\"umax_ms\", 1)", "u max (m/s)", 10.0),
    ("format_number(\"pmax_kpa\", 0)", "p max (kPa)", 10.0),
];

/// Every path on the overview, from `atlas_pages`.
const OVERVIEW_COLUMNS: [Column; 5] = [
    ("\"path_id\"", "path", 18.0),
    ("\"name\"", "name", 24.0),
    ("CASE WHEN \"status\" <> 'ok' THEN 'failed: see its page' WHEN \"runouts_failed\" > 0 THEN \"runouts_failed\" || ' of ' || (\"runouts_ok\" + \"runouts_failed\") || ' do not stand' ELSE 'ok' END", "status", 26.0),
    ("format_number(\"beta_deg\", 1)", "beta (°)", 10.0),
    ("\"range\"", "range", 20.0),
];

/// Every scenario of every path on the overview, a row each, from the
/// `runout` table in its order (the paths' input order, each path's
/// scenarios in the model's order).
/// The page table's columns but the distance past beta, after the path.
const OVERVIEW_SCENARIO_COLUMNS: [Column; 7] = [
    ("\"path_id\"", "path", 15.0),
    SCENARIO_COLUMNS[0],
    SCENARIO_COLUMNS[1],
    SCENARIO_COLUMNS[2],
    SCENARIO_COLUMNS[3],
    SCENARIO_COLUMNS[5],
    SCENARIO_COLUMNS[6],
];

/// A table's width on the page: its columns, their cell margins and the
/// grid lines between them.
#[cfg(test)]
fn table_width(columns: &[Column]) -> f64 {
    columns.iter().map(|c| c.2 + 2.0 * CELL_MARGIN).sum::<f64>() + GRID * (columns.len() + 1) as f64
}

/// An attribute table of `layer` and the frame it is drawn in.
#[allow(clippy::too_many_arguments)]
fn table(
    uuid: &str,
    layer: Layer,
    filter: &str,
    sort: &str,
    columns: &[Column],
    rows: usize,
    at: (f64, f64),
    size: (f64, f64),
    excluded: &str,
) -> (String, String) {
    let column = |f: &str, h: &str, w: f64| {
        format!("          <column attribute=\"{}\" heading=\"{}\" hAlignment=\"1\" vAlignment=\"128\" width=\"{w}\" sortByRank=\"0\" sortOrder=\"0\"/>\n", xml(f), xml(h))
    };
    let columns: String = columns.iter().map(|(f, h, w)| column(f, h, *w)).collect();
    let sort = column(sort, "", 0.0);
    let (name, lid) = (layer.name(), id(layer.name()));
    let multiframe = format!(
        "    <LayoutMultiFrame type=\"{ATTRIBUTE_TABLE}\" uuid=\"{{{uuid}}}\" templateUuid=\"{{{uuid}}}\" source=\"0\" vectorLayer=\"{lid}\" vectorLayerName=\"{name}\" vectorLayerSource=\"./runout.gpkg|layername={name}\" vectorLayerProvider=\"ogr\" filterFeatures=\"true\" featureFilter=\"{}\" maxFeatures=\"{rows}\" showGrid=\"1\" gridStrokeWidth=\"{GRID}\" cellMargin=\"{CELL_MARGIN}\" resizeMode=\"0\" emptyTableMode=\"0\" headerMode=\"0\" wrapBehavior=\"1\" showEmptyRows=\"0\" useConditionalStyling=\"1\">\n        <childFrame uuid=\"{{{uuid}-frame}}\" templateUuid=\"{{{uuid}-frame}}\"/>\n        <headerTextFormat><text-style fontFamily=\"DejaVu Sans\" fontSize=\"6.5\" fontWeight=\"75\" textColor=\"0,0,0,255\"/></headerTextFormat>\n        <contentTextFormat><text-style fontFamily=\"DejaVu Sans\" fontSize=\"6.5\" textColor=\"0,0,0,255\"/></contentTextFormat>\n        <displayColumns>\n{columns}        </displayColumns>\n        <sortColumns>\n{sort}        </sortColumns>\n    </LayoutMultiFrame>\n",
        xml(filter)
    );
    let frame = item(
        FRAME,
        &format!("{uuid}-frame"),
        at,
        size,
        5,
        &format!(" multiFrame=\"{{{uuid}}}\" multiFrameTemplateUuid=\"{{{uuid}}}\" sectionX=\"0\" sectionY=\"0\" sectionWidth=\"{}\" sectionHeight=\"{}\" hidePageIfEmpty=\"0\" hideBackgroundIfEmpty=\"1\"", size.0, size.1),
        &excluded_where(excluded),
    );
    (multiframe, frame)
}

/// The block that says what the page shows: each scenario in words, the
/// model, the DEM, and when and by what the run was made.
fn about(input: &ProjectInput) -> String {
    let opts = input.opts;
    let mut by_rank = opts.levels.clone();
    by_rank.sort_by_key(|l| opts.rank(*l));
    let mut s = String::from("Scenarios (colours as in the map, the plot and the tables):\n");
    for l in by_rank {
        let _ = writeln!(s, "  {}", l.meaning());
    }
    let _ = writeln!(s, "Dashed run-out lines do not stand (outside the model, or no speeds): see the table.");
    if input.layers.contains(&Layer::Contours) {
        let interval = crate::io::output::contours::interval_expression();
        let _ = writeln!(
            s,
            "Contours every [% {interval} %] m, index contours every [% {} * ({interval}) %] m, labelled; grid in the project CRS.",
            crate::io::output::contours::INDEX_EVERY
        );
    }
    if input.layers.contains(&Layer::RunoutBand) {
        let _ = writeln!(s, "Broad strokes along the path: each run-out's 95 % interval, from the fit's bootstrap.");
    }
    let _ = writeln!(
        s,
        "Pressure classes, not hazard zones: P = rho u², rho {} kg/m³, highest of the scenarios that stand.",
        crate::science::numbers::shown(input.zones.rho)
    );
    let f = input.facts;
    // A path's page states the path's own model (a region's range may
    // differ from the run's); the overview, the run's.
    let _ = writeln!(
        s,
        "Run-out model: [% CASE WHEN attribute(@atlas_feature, 'kind') = 'path' AND coalesce(attribute(@atlas_feature, 'range_model'), '') <> '' THEN attribute(@atlas_feature, 'range_model') ELSE '{}' END %]",
        opts.model_words.replace('\'', "''")
    );
    let _ = writeln!(s, "DEM: {} ({:.2} m cells; {})", f.dem, f.dem_cell_m, f.dem_crs);
    s + "Run [% @runout_run_time %] by runout [% @runout_version %]"
}

pub fn layout(input: &ProjectInput, list: &[Layer]) -> String {
    let mut items = String::new();
    let page = item(PAGE, "runout-page", (0.0, 0.0), PAGE_SIZE, 0, "", "");
    let title = "[% CASE WHEN \"kind\" = 'overview' THEN 'Overview: ' || CASE WHEN aggregate('runout_atlas_pages', 'count', \"page\", filter:=\"kind\" = 'path') = 1 THEN '1 path' ELSE aggregate('runout_atlas_pages', 'count', \"page\", filter:=\"kind\" = 'path') || ' paths' END || ', their beta points and pressure envelopes' WHEN \"name\" = \"path_id\" OR \"name\" = '' THEN \"path_id\" || ': run-out and pressure' ELSE \"name\" || ' (' || \"path_id\" || '): run-out and pressure' END %]";
    items += &label("runout-title", (10.0, 6.0), (277.0, 9.0), title, &sans(16.0, true), INK, "");
    items += &label("runout-subtitle", (10.0, 14.0), (277.0, 5.0), &subtitle(input), &sans(9.0, false), INK, "");
    // The map zooms to the page's frame with a margin, in the DEM's CRS.
    items += &item(
        MAP,
        MAP_ID,
        MAP_AT,
        MAP_SIZE,
        1,
        " drawCanvasItems=\"true\" keepLayerSet=\"false\" followPreset=\"false\" mapRotation=\"0\" frame=\"true\"",
        &format!(
            // An extent of the frame's shape: QGIS fits the frame to it, and
            // to each page's rectangle, which is the frame at the page's
            // standard scale (pages::framed), with no margin of its own.
            "        <Extent xmin=\"0\" ymin=\"0\" xmax=\"{}\" ymax=\"{}\"/>\n        <crs>{}</crs>\n        <LayerSet/>\n{}        <AtlasMap atlasDriven=\"1\" scalingMode=\"2\" margin=\"0\"/>\n",
            MAP_SIZE.0,
            MAP_SIZE.1,
            spatialrefsys(input.crs_wkt),
            COORDINATE_GRID
        ),
    );
    items += &item(
        PICTURE,
        "runout-north",
        (MAP_AT.0 + MAP_SIZE.0 - 15.0, MAP_AT.1 + 3.0),
        (12.0, 12.0),
        4,
        &format!(" file=\":/images/north_arrows/layout_default_north_arrow.svg\" mode=\"0\" resizeMode=\"0\" mapUuid=\"{{{MAP_ID}}}\" northMode=\"0\" northOffset=\"0\" pictureRotation=\"0\" anchorPoint=\"4\""),
        "",
    );
    let below_map = MAP_AT.1 + MAP_SIZE.1 + 2.0;
    items += &item(
        SCALEBAR,
        "runout-scale",
        (12.0, below_map),
        (70.0, 12.0),
        4,
        &format!(" mapUuid=\"{{{MAP_ID}}}\" style=\"Single Box\" unitType=\"meters\" unitLabel=\"m\" numSegments=\"2\" numSegmentsLeft=\"0\" numMapUnitsPerScaleBarUnit=\"1\" segmentSizeMode=\"1\" minBarWidth=\"30\" maxBarWidth=\"60\" height=\"2\" labelBarSpace=\"1.5\" boxContentSpace=\"1\" alignment=\"0\""),
        "        <text-style fontFamily=\"DejaVu Sans\" fontSize=\"8\" fontSizeUnit=\"Point\" textColor=\"35,35,35,255\"/>\n",
    );
    let scale = format!("scale 1:[% format_number(map_get(item_variables('{MAP_ID}'), 'map_scale'), 0) %]");
    items += &label("runout-numeric-scale", (86.0, below_map + 1.0), (84.0, 5.0), &scale, &sans(8.0, false), INK, "");
    let disclaimer = &input.opts.sheet.disclaimer;
    if !disclaimer.is_empty() {
        items +=
            &label("runout-disclaimer", (86.0, below_map + 6.0), (84.0, 12.0), disclaimer, &sans(5.5, false), INK, "");
    }
    items += &locator(input);

    let (cx, cw) = COLUMN;
    // A path's page: its long-profile plot, or why it has none.
    items += &item(
        PICTURE,
        "runout-plot",
        (cx, 21.0),
        (cw, 60.0),
        2,
        " file=\"\" mode=\"2\" resizeMode=\"0\" anchorPoint=\"0\" frame=\"true\"",
        &defined(&[
            ("dataDefinedSource", "@project_folder || '/' || \"plot\"".into()),
            ("dataDefinedExcludeExports", format!("{NOT_A_PATH_PAGE} OR coalesce(\"plot\", '') = ''")),
        ]),
    );
    let failed = "[% 'No results for this path: ' || \"status\" %]";
    items += &label(
        "runout-failed",
        (cx, 21.0),
        (cw, 60.0),
        failed,
        &sans(11.0, true),
        ALARM,
        &excluded_where(&format!("{NOT_A_PATH_PAGE} OR \"status\" = 'ok'")),
    );
    let beta = "[% CASE WHEN \"status\" <> 'ok' THEN '' ELSE 'beta point ' || format_number(\"beta_deg\", 1) || '°' || CASE WHEN \"beta_source\" = 'given' THEN ' (set by hand; by the rule ' || coalesce(format_number(\"beta_rule_deg\", 1) || '°', 'none') || ')' ELSE '' END || ' at x = ' || format_number(\"x_beta_m\", 0) || ' m, z = ' || format_number(\"z_beta_m\", 0) || ' m; ' || \"runouts_ok\" || ' of ' || CASE WHEN \"runouts_ok\" + \"runouts_failed\" = 1 THEN '1 scenario' ELSE (\"runouts_ok\" + \"runouts_failed\") || ' scenarios' END || ' complete' END %]";
    items +=
        &label("runout-beta", (cx, 82.0), (cw, 7.5), beta, &sans(8.0, false), INK, &excluded_where(NOT_A_PATH_PAGE));
    let (scenarios, scenario_frame) = table(
        "runout-table",
        Layer::Runout,
        "\"path_id\" = attribute(@atlas_feature, 'path_id')",
        "\"scenario_rank\"",
        &SCENARIO_COLUMNS,
        30,
        (cx, 90.5),
        (cw, 48.5),
        // A failed path has no scenarios: its reason says why.
        &format!("{NOT_A_PATH_PAGE} OR attribute(@atlas_feature, 'status') <> 'ok'"),
    );
    items += &scenario_frame;
    let (overview, overview_frame) = table(
        "runout-overview",
        Layer::Pages,
        "\"kind\" = 'path'",
        "\"page\"",
        &OVERVIEW_COLUMNS,
        OVERVIEW_ROWS,
        (cx, 21.0),
        (cw, 52.0),
        NOT_THE_OVERVIEW,
    );
    items += &overview_frame;
    let (overview_scenarios, overview_scenarios_frame) = table(
        "runout-overview-scenarios",
        Layer::Runout,
        "true",
        "$id",
        &OVERVIEW_SCENARIO_COLUMNS,
        OVERVIEW_SCENARIO_ROWS,
        (cx, 75.0),
        (cw, 62.0),
        NOT_THE_OVERVIEW,
    );
    items += &overview_scenarios_frame;
    let more = format!("[% CASE WHEN aggregate('runout_atlas_pages', 'count', \"page\", filter:=\"kind\" = 'path') > {OVERVIEW_ROWS} OR aggregate('runout_runout', 'count', \"scenario_rank\") > {OVERVIEW_SCENARIO_ROWS} THEN 'The first {OVERVIEW_ROWS} of ' || aggregate('runout_atlas_pages', 'count', \"page\", filter:=\"kind\" = 'path') || ' paths and {OVERVIEW_SCENARIO_ROWS} of ' || aggregate('runout_runout', 'count', \"scenario_rank\") || ' scenarios; every one is in paths.csv and runout.csv, and each path has a page of its own.' ELSE '' END %]");
    items +=
        &label("runout-more", (cx, 137.5), (cw, 2.5), &more, &sans(7.0, false), INK, &excluded_where(NOT_THE_OVERVIEW));

    // The legend: the layers shown, as the map filters them.
    let legend_layers: String = list
        .iter()
        // The band repeats the run-out lines' colours: the about block says
        // what it is, and the legend keeps to what fits it.
        // So do the contours' interval.
        .filter(|l| {
            shown(**l, input)
                && !l.from_dem()
                && ![Layer::Runout, Layer::RunoutBand, Layer::Contours].contains(l)
        })
        .map(|l| format!("          <layer-tree-layer id=\"{}\" name=\"{}\" providerKey=\"ogr\" checked=\"Qt::Checked\" expanded=\"1\"/>\n", id(l.name()), xml(l.title())))
        .collect();
    let styles = format!(
        "        <styles>\n          <style name=\"title\" marginBottom=\"1\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"group\" marginTop=\"2\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"subgroup\" marginTop=\"2\" marginBottom=\"1\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"symbol\" marginTop=\"1.2\"><styleFont description=\"{}\" style=\"\"/></style>\n          <style name=\"symbolLabel\" marginTop=\"1.2\" marginLeft=\"1.5\"><styleFont description=\"{}\" style=\"\"/></style>\n        </styles>\n",
        sans(8.0, true),
        sans(7.5, true),
        sans(7.0, true),
        sans(7.0, false),
        sans(7.0, false)
    );
    items += &item(
        LEGEND,
        "runout-legend",
        (cx, 140.5),
        (cw, 30.0),
        5,
        &format!(" map_uuid=\"{{{MAP_ID}}}\" title=\"\" columnCount=\"3\" splitLayer=\"1\" equalColumnWidth=\"0\" symbolWidth=\"6\" symbolHeight=\"3\" resizeToContents=\"0\" legendFilterByMap=\"1\" legendFilterByAtlas=\"0\" wrapChar=\"\" columnSpace=\"3\""),
        &format!("{styles}        <layer-tree-group>\n{legend_layers}        </layer-tree-group>\n"),
    );
    items += &label("runout-about", (cx, 171.5), (cw, 36.5), &about(input), &sans(6.0, false), INK, "");

    let pages = id(Layer::Pages.name());
    let name = Layer::Pages.name();
    format!(
        "  <Layouts>\n    <Layout name=\"{LAYOUT_NAME}\" units=\"mm\" printResolution=\"300\" worldFileMap=\"\">\n      <PageCollection>\n{page}      </PageCollection>\n{items}{scenarios}{overview}{overview_scenarios}      <Atlas enabled=\"1\" coverageLayer=\"{pages}\" coverageLayerName=\"{name}\" coverageLayerSource=\"./runout.gpkg|layername={name}\" coverageLayerProvider=\"ogr\" hideCoverage=\"1\" pageNameExpression=\"{}\" filenamePattern=\"{}\" sortFeatures=\"1\" sortKey=\"page\" sortAscending=\"1\" filterFeatures=\"0\"/>\n    </Layout>\n  </Layouts>\n",
        xml("CASE WHEN \"kind\" = 'overview' THEN 'overview' ELSE \"name\" END"),
        xml("'runout_' || \"page\""),
    )
}

/// The subtitle: the map's title (or the run's), then the signing block's
/// fields given and the run's date.
fn subtitle(input: &ProjectInput) -> String {
    let sheet = &input.opts.sheet;
    let mut parts = vec![if sheet.title.is_empty() { input.title.to_string() } else { sheet.title.clone() }];
    parts.extend(sheet.signing().into_iter().map(|(k, v)| format!("{k}: {v}")));
    parts.push("Date: [% left(@runout_run_time, 10) %]".into());
    parts.join("  ·  ")
}

/// The map's coordinate grid in the project CRS: small crosses inside the
/// map, ticks on its frame and the coordinates inside its edges, at an
/// interval QGIS picks between 30 and 60 mm on the page whatever the scale.
const COORDINATE_GRID: &str = "        <ComposerMapGrid name=\"coordinates\" uuid=\"{runout-grid}\" show=\"1\" position=\"3\" blendMode=\"0\" gridStyle=\"1\" crossLength=\"1.5\" unit=\"3\" minimumIntervalWidth=\"30\" maximumIntervalWidth=\"60\" intervalX=\"1000\" intervalY=\"1000\" offsetX=\"0\" offsetY=\"0\" gridFrameStyle=\"2\" gridFrameWidth=\"1.5\" gridFrameMargin=\"0\" gridFramePenThickness=\"0.2\" gridFramePenColor=\"35,35,35,255\" gridFrameSideFlags=\"15\" frameFillColor1=\"255,255,255,255\" frameFillColor2=\"0,0,0,255\" showAnnotation=\"1\" annotationFormat=\"0\" annotationPrecision=\"0\" frameAnnotationDistance=\"1.8\" leftAnnotationDisplay=\"0\" rightAnnotationDisplay=\"3\" topAnnotationDisplay=\"3\" bottomAnnotationDisplay=\"0\" leftAnnotationPosition=\"0\" rightAnnotationPosition=\"0\" topAnnotationPosition=\"0\" bottomAnnotationPosition=\"0\" leftAnnotationDirection=\"1\" rightAnnotationDirection=\"0\" topAnnotationDirection=\"0\" bottomAnnotationDirection=\"0\" leftFrameDivisions=\"0\" rightFrameDivisions=\"0\" topFrameDivisions=\"0\" bottomFrameDivisions=\"0\" rotatedTicksEnabled=\"0\" rotatedAnnotationsEnabled=\"0\" annotationExpression=\"\">\n          <lineStyle><symbol type=\"line\" name=\"\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\"><layer class=\"SimpleLine\" enabled=\"1\" locked=\"0\" pass=\"0\"><prop k=\"line_color\" v=\"35,35,35,200\"/><prop k=\"line_width\" v=\"0.2\"/></layer></symbol></lineStyle>\n          <markerStyle><symbol type=\"marker\" name=\"\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\"><layer class=\"SimpleMarker\" enabled=\"1\" locked=\"0\" pass=\"0\"><prop k=\"size\" v=\"1\"/></layer></symbol></markerStyle>\n          <text-style fontFamily=\"DejaVu Sans\" fontSize=\"6\" fontSizeUnit=\"Point\" textColor=\"35,35,35,255\"><text-buffer bufferDraw=\"1\" bufferSize=\"0.6\" bufferSizeUnits=\"MM\" bufferColor=\"255,255,255,255\" bufferOpacity=\"0.8\"/></text-style>\n        </ComposerMapGrid>\n";

/// Where the page lies in the run's region: a small map of every path on
/// the terrain in the main map's top-left corner, the page's frame drawn
/// on it; its extent is the overview page's. Not on the overview itself.
fn locator(input: &ProjectInput) -> String {
    let layer = |l: Layer, provider: &str| {
        format!("          <Layer provider=\"{provider}\" name=\"{}\">{}</Layer>\n", l.name(), id(l.name()))
    };
    let mut layers = String::new();
    if input.layers.contains(&Layer::Paths) {
        layers += &layer(Layer::Paths, "ogr");
    }
    layers += &layer(Layer::Hillshade, "gdal");
    // The overview's frame and as much again around it: the page's frame,
    // at most the overview's size, stands inside its surroundings.
    let g = "geometry(get_feature('runout_atlas_pages', 'page', 0))";
    let (w, h) = (format!("(x_max({g}) - x_min({g}))"), format!("(y_max({g}) - y_min({g}))"));
    let body = format!(
        "        <Extent xmin=\"0\" ymin=\"0\" xmax=\"1\" ymax=\"1\"/>\n        <crs>{}</crs>\n        <LayerSet>\n{layers}        </LayerSet>\n        <ComposerMapOverview name=\"page\" uuid=\"{{runout-locator-frame}}\" show=\"1\" frameMap=\"{{{MAP_ID}}}\" position=\"3\" blendMode=\"0\" inverted=\"0\" centered=\"0\">\n          <symbol type=\"fill\" name=\"\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\"><layer class=\"SimpleFill\" enabled=\"1\" locked=\"0\" pass=\"0\"><prop k=\"color\" v=\"200,0,0,0\"/><prop k=\"outline_color\" v=\"200,0,0,255\"/><prop k=\"outline_width\" v=\"0.4\"/><prop k=\"style\" v=\"solid\"/></layer></symbol>\n        </ComposerMapOverview>\n        <AtlasMap atlasDriven=\"0\" scalingMode=\"2\" margin=\"0\"/>\n{}",
        spatialrefsys(input.crs_wkt),
        defined(&[
            ("dataDefinedMapXMin", format!("x_min({g}) - 0.5 * {w}")),
            ("dataDefinedMapYMin", format!("y_min({g}) - 0.5 * {h}")),
            ("dataDefinedMapXMax", format!("x_max({g}) + 0.5 * {w}")),
            ("dataDefinedMapYMax", format!("y_max({g}) + 0.5 * {h}")),
            ("dataDefinedExcludeExports", NOT_A_PATH_PAGE.to_string()),
        ])
    );
    item(
        MAP,
        "runout-locator",
        (MAP_AT.0 + 2.0, MAP_AT.1 + 2.0),
        LOCATOR_SIZE,
        6,
        " drawCanvasItems=\"true\" keepLayerSet=\"true\" followPreset=\"false\" mapRotation=\"0\" frame=\"true\" background=\"true\"",
        &body,
    )
}

/// The locator's size on the page (mm).
const LOCATOR_SIZE: (f64, f64) = (34.0, 34.0);

/// Rows of the overview's tables of paths and of scenarios; beyond them, a
/// note says where the others are.
const OVERVIEW_ROWS: usize = 12;
const OVERVIEW_SCENARIO_ROWS: usize = 12;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_fit_the_column_beside_the_map() {
        for columns in [&SCENARIO_COLUMNS[..], &OVERVIEW_COLUMNS[..], &OVERVIEW_SCENARIO_COLUMNS[..]] {
            let w = table_width(columns);
            assert!(w <= COLUMN.1, "{w} mm in a column of {} mm", COLUMN.1);
        }
        assert!(COLUMN.0 + COLUMN.1 <= PAGE_SIZE.0 - 5.0);
        assert!(MAP_AT.0 + MAP_SIZE.0 < COLUMN.0);
    }
}
