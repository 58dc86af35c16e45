//! QGIS styles (QML) for the map layers, so that they open styled: written
//! beside each GeoJSON file (QGIS loads `name.qml` with `name.geojson`) and
//! into the GeoPackage's `layer_styles` table (QGIS's default style there).

use super::table::{boolean, text, timestamp, Table};
use crate::io::output::layer::{Geometry, Layer, Quantity, Styling};
use crate::io::output::options::OutputOptions;
use crate::science::analysis::ZoneConfig;

/// Colours for ordered classes, light to dark (RGB).
const RAMP: [(u8, u8, u8); 6] =
    [(255, 255, 178), (254, 217, 118), (254, 178, 76), (253, 141, 60), (240, 59, 32), (189, 0, 38)];
/// The Swiss hazard colours for three pressure classes.
const SWISS: [(u8, u8, u8); 3] = [(255, 230, 0), (0, 112, 255), (230, 0, 0)];

fn ramp(k: usize, count: usize) -> (u8, u8, u8) {
    super::palette::spread(&RAMP, k, count)
}

#[derive(Clone, Copy)]
enum Geom {
    Line,
    Fill,
    Marker,
}

fn symbol(name: &str, geom: Geom, color: (u8, u8, u8), extra: &[(&str, &str)]) -> String {
    symbol_with(name, geom, color, extra, &[])
}

/// A symbol with data-defined properties `defined` beside the muting of
/// other paths' features.
fn symbol_with(
    name: &str,
    geom: Geom,
    (r, g, b): (u8, u8, u8),
    extra: &[(&str, &str)],
    defined: &[(&str, String)],
) -> String {
    let color = format!("{r},{g},{b},255");
    let (kind, class, mut props): (&str, &str, Vec<(String, String)>) = match geom {
        Geom::Line => (
            "line",
            "SimpleLine",
            vec![("line_color".into(), color), ("line_width".into(), "1.4".into()), ("capstyle".into(), "flat".into())],
        ),
        Geom::Fill => (
            "fill",
            "SimpleFill",
            vec![
                ("color".into(), format!("{r},{g},{b},150")),
                // No outline: adjacent zones meet without a seam.
                ("outline_style".into(), "no".into()),
            ],
        ),
        Geom::Marker => (
            "marker",
            "SimpleMarker",
            vec![
                ("color".into(), color),
                ("size".into(), "2.6".into()),
                ("outline_color".into(), "35,35,35,255".into()),
            ],
        ),
    };
    // An extra property replaces the default of the same key.
    for (k, v) in extra {
        match props.iter_mut().find(|(key, _)| key == k) {
            Some(p) => p.1 = v.to_string(),
            None => props.push((k.to_string(), v.to_string())),
        }
    }
    // On an atlas page of one path, the other paths' features are grey.
    let colour_of = |key: &str| props.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone()).unwrap_or_default();
    let muted = match geom {
        Geom::Line => vec![("outlineColor", colour_of("line_color"), MUTED_LINE)],
        Geom::Fill => vec![("fillColor", colour_of("color"), MUTED_FILL)],
        Geom::Marker => {
            vec![
                ("fillColor", colour_of("color"), MUTED_LINE),
                ("outlineColor", colour_of("outline_color"), MUTED_LINE),
            ]
        }
    };
    let muted: Vec<(&str, String)> = muted
        .into_iter()
        .map(|(key, own, grey)| (key, format!("CASE WHEN {OTHER_PATH} THEN '{grey}' ELSE '{own}' END")))
        .chain(defined.iter().cloned())
        .collect();
    let props: String = props.iter().map(|(k, v)| format!("          <prop k=\"{k}\" v=\"{v}\"/>\n")).collect();
    format!(
        "      <symbol type=\"{kind}\" name=\"{name}\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\">\n        <layer class=\"{class}\" enabled=\"1\" locked=\"0\" pass=\"0\">\n{props}{}        </layer>\n      </symbol>\n",
        data_defined("data_defined_properties", &muted)
    )
}

/// True for a feature of another path than the atlas page's: false
/// outside the atlas (the map window) and on its overview page. A legend
/// draws its symbols with the atlas page itself as the feature: a page has
/// a `kind`, the map's features have none.
pub const OTHER_PATH: &str = "(attribute(@atlas_feature, 'kind') = 'path' AND attribute($currentfeature, 'kind') IS NULL AND \"path_id\" IS NOT attribute(@atlas_feature, 'path_id'))";
/// Other paths' lines and points, and their fills, on a path's page.
const MUTED_LINE: &str = "165,165,165,140";
const MUTED_FILL: &str = "190,190,190,70";

/// QGIS's data-defined properties: element `element` holding each
/// (property, expression).
pub(super) fn data_defined(element: &str, properties: &[(&str, String)]) -> String {
    let props: String = properties
        .iter()
        .map(|(name, expression)| {
            format!(
                "              <Option name=\"{name}\" type=\"Map\">\n                <Option name=\"active\" type=\"bool\" value=\"true\"/>\n                <Option name=\"expression\" type=\"QString\" value=\"{}\"/>\n                <Option name=\"type\" type=\"int\" value=\"3\"/>\n              </Option>\n",
                xml(expression)
            )
        })
        .collect();
    format!(
        "          <{element}>\n            <Option type=\"Map\">\n              <Option name=\"name\" type=\"QString\" value=\"\"/>\n              <Option name=\"properties\" type=\"Map\">\n{props}              </Option>\n              <Option name=\"type\" type=\"QString\" value=\"collection\"/>\n            </Option>\n          </{element}>\n"
    )
}

/// A layer's style: its renderer and its labels, as QGIS writes them
/// inside a QML document or a project's `maplayer`.
pub struct Style {
    pub renderer: String,
    /// Empty for a layer without labels.
    pub labeling: String,
}

impl Style {
    pub fn labels_enabled(&self) -> bool {
        !self.labeling.is_empty()
    }

    /// The style as a QML document.
    pub fn qml(&self) -> String {
        format!(
            "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n<qgis version=\"3.22.0\" styleCategories=\"Symbology|Labeling\" labelsEnabled=\"{}\">\n{}{}</qgis>\n",
            self.labels_enabled() as u8,
            self.renderer,
            self.labeling
        )
    }
}

fn document(renderer: &str, labels: &str) -> Style {
    Style { renderer: renderer.to_string(), labeling: labels.to_string() }
}

/// Categories on `attr` with `symbol` k for value `values[k]`.
fn categories(attr: &str, values: &[String], labels: &[String], symbols: &str, order_by: Option<&str>) -> String {
    let cats: String = values
        .iter()
        .zip(labels)
        .enumerate()
        .map(|(k, (v, l))| {
            format!("      <category value=\"{}\" symbol=\"{k}\" label=\"{}\" render=\"true\"/>\n", xml(v), xml(l))
        })
        .collect();
    let (enabled, order) = match order_by {
        Some(field) => (
            "1",
            format!("    <orderby>\n      <orderByClause asc=\"1\" nullsFirst=\"0\">&quot;{field}&quot;</orderByClause>\n    </orderby>\n"),
        ),
        None => ("0", String::new()),
    };
    format!(
        "  <renderer-v2 type=\"categorizedSymbol\" attr=\"{attr}\" symbollevels=\"0\" enableorderby=\"{enabled}\" forceraster=\"0\">\n    <categories>\n{cats}    </categories>\n    <symbols>\n{symbols}    </symbols>\n{order}  </renderer-v2>\n"
    )
}

/// A style that colours features by their `class_index`, one category per
/// class, labelled with the class names.
fn by_class(labels: &[String], colors: &[(u8, u8, u8)], geom: Geom) -> Style {
    let syms: String = colors.iter().enumerate().map(|(k, c)| symbol(&k.to_string(), geom, *c, &[])).collect();
    let values: Vec<String> = (0..labels.len()).map(|k| k.to_string()).collect();
    document(&categories("class_index", &values, labels, &syms, None), "")
}

/// One rule per scenario, each with a rule per class; only the scenario
/// `shown` is ticked, so that one scenario's zones show at a time.
fn by_scenario_and_class(
    scenarios: &[String],
    shown: &str,
    labels: &[String],
    colors: &[(u8, u8, u8)],
    geom: Geom,
) -> Style {
    let mut rules = String::new();
    let mut syms = String::new();
    for (j, sc) in scenarios.iter().enumerate() {
        let check = if sc == shown { "" } else { " checkstate=\"0\"" };
        let filter = xml(&format!("\"scenario\" = '{sc}'"));
        rules.push_str(&format!("      <rule key=\"s{j}\" label=\"{}\" filter=\"{filter}\"{check}>\n", xml(sc)));
        for (k, (l, c)) in labels.iter().zip(colors).enumerate() {
            let name = format!("{}", j * labels.len() + k);
            let filter = xml(&format!("\"class_index\" = {k}"));
            rules.push_str(&format!(
                "        <rule key=\"s{j}c{k}\" symbol=\"{name}\" label=\"{}\" filter=\"{filter}\"/>\n",
                xml(l)
            ));
            syms.push_str(&symbol(&name, geom, *c, &[]));
        }
        rules.push_str("      </rule>\n");
    }
    let renderer = format!(
        "  <renderer-v2 type=\"RuleRenderer\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n    <rules key=\"root\">\n{rules}    </rules>\n    <symbols>\n{syms}    </symbols>\n  </renderer-v2>\n"
    );
    document(&renderer, "")
}

/// Run-out lines or points categorised by `scenario_rank`, drawn in rank
/// order so that the most extreme is on top; lines `line_width` mm wide,
/// dashed where `dashed` holds.
fn by_scenario(scenarios: &[String], geom: Geom, labels: &str, line_width: &str, dashed: Option<&str>) -> Style {
    let n = scenarios.len();
    let line = [("line_width", line_width)];
    let extra: &[(&str, &str)] = match geom {
        Geom::Line => &line,
        _ => &[],
    };
    let dash: Vec<(&str, String)> =
        dashed.map(|f| ("outlineStyle", format!("CASE WHEN {f} THEN 'dash' ELSE 'solid' END"))).into_iter().collect();
    let syms: String = (1..=n)
        .map(|r| symbol_with(&(r - 1).to_string(), geom, super::palette::scenario_rgb(r, n), extra, &dash))
        .collect();
    let values: Vec<String> = (1..=n).map(|r| r.to_string()).collect();
    document(&categories("scenario_rank", &values, scenarios, &syms, Some("scenario_rank")), labels)
}

/// What a run-out's label adds where the run-out does not stand, or lies
/// on the straight extension past the drawn end (`--extend-runout`).
/// In short, on the label's one line; the table beside the map and
/// runout.csv say it in full.
fn runout_caveat() -> String {
    use crate::science::analysis::Standing;
    format!(
        "CASE WHEN \"standing\" = '{}' THEN ' · outside the model' WHEN \"standing\" = '{}' THEN ' · no speeds' ELSE '' END || CASE WHEN \"extended_m\" > 0 THEN ' · on the extension' ELSE '' END",
        Standing::OutsideModel.word(),
        Standing::NoSpeeds.word()
    )
}
/// On the overview, where many paths' run-outs meet, a run-out's label is
/// its path and scenario alone ("Gar23 p 0.9"): the line's dash says
/// whether it stands, the overview's table says the rest.
const ON_THE_OVERVIEW: &str = "attribute(@atlas_feature, 'kind') = 'overview'";

/// A run-out whose results do not all stand: drawn dashed.
/// (A legend draws its symbols with the atlas page as the feature, which
/// has no `standing`: solid there.)
fn not_standing() -> String {
    let ok = crate::science::analysis::Standing::Ok.word();
    format!("coalesce(attribute($currentfeature, 'standing'), '{ok}') <> '{ok}'")
}

/// A layer's labels: `text` an expression (or a field name), `placement`
/// QGIS's placement mode (0 around a point, 2 parallel to a line, 4
/// horizontal), `flags` its line placement flags, `dist` mm from the
/// feature, with a white halo. `every`: drawn even where labels collide;
/// `show`: the features labelled (by default every feature of the page's
/// own path); `repeat_mm`: along a line, again every so many mm (0: once).
struct Labels<'a> {
    text: &'a str,
    is_expression: bool,
    placement: u8,
    flags: u8,
    dist: f64,
    obstacle: bool,
    every: bool,
    show: Option<String>,
    repeat_mm: f64,
    size_pt: f64,
    colour: &'a str,
}

impl Labels<'_> {
    fn new(text: &str, is_expression: bool, placement: u8, flags: u8, dist: f64, obstacle: bool) -> Labels<'_> {
        Labels {
            text,
            is_expression,
            placement,
            flags,
            dist,
            obstacle,
            every: false,
            show: None,
            repeat_mm: 0.0,
            size_pt: 8.0,
            colour: "35,35,35,255",
        }
    }

    fn xml(&self) -> String {
        let Labels { text, is_expression, placement, flags, dist, obstacle, every, repeat_mm, size_pt, colour, .. } =
            self;
        // A label may run past a short line's ends: far for run-out lines
        // (`every`), a little for the others.
        let overrun = match (every, placement) {
            (true, _) => 80,
            (false, 2) => 20,
            _ => 0,
        };
        // Other paths' features are not labelled on a path's page.
        let show = self.show.clone().unwrap_or_else(|| format!("NOT {OTHER_PATH}"));
        format!(
            "  <labeling type=\"simple\">\n    <settings calloutType=\"simple\">\n      <text-style fieldName=\"{}\" isExpression=\"{}\" fontSize=\"{size_pt}\" fontSizeUnit=\"Point\" textColor=\"{colour}\" textOpacity=\"1\">\n        <text-buffer bufferDraw=\"1\" bufferSize=\"0.8\" bufferSizeUnits=\"MM\" bufferColor=\"255,255,255,255\" bufferOpacity=\"0.85\" bufferJoinStyle=\"128\" bufferNoFill=\"1\"/>\n      </text-style>\n      <placement placement=\"{placement}\" placementFlags=\"{flags}\" dist=\"{dist}\" distUnits=\"MM\" repeatDistance=\"{repeat_mm}\" repeatDistanceUnits=\"MM\" overrunDistance=\"{overrun}\" overrunDistanceUnit=\"MM\"/>\n      <rendering obstacle=\"{}\" obstacleFactor=\"1\" obstacleType=\"1\" displayAll=\"{}\" upsidedownLabels=\"0\" drawLabels=\"1\"/>\n{}    </settings>\n  </labeling>\n",
            xml(text),
            *is_expression as u8,
            *obstacle as u8,
            *every as u8,
            data_defined("dd_properties", &[("Show", show)]),
        )
    }
}

fn labels(text: &str, is_expression: bool, placement: u8, flags: u8, dist: f64, obstacle: bool) -> String {
    Labels::new(text, is_expression, placement, flags, dist, obstacle).xml()
}

fn single(geom: Geom, color: (u8, u8, u8), extra: &[(&str, &str)], labels: &str) -> Style {
    let renderer = format!(
        "  <renderer-v2 type=\"singleSymbol\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n    <symbols>\n{}    </symbols>\n  </renderer-v2>\n",
        symbol("0", geom, color, extra)
    );
    document(&renderer, labels)
}

/// Paths: grey, a failed path red and dashed; the name along the path, with
/// what failed; paths do not push other labels away.
fn paths() -> Style {
    let rule = |key: &str, label: &str, filter: &str, symbol: &str| {
        format!("      <rule key=\"{key}\" symbol=\"{symbol}\" label=\"{label}\" filter=\"{}\"/>\n", xml(filter))
    };
    let rules = [
        rule("ok", "path", "\"status\" = 'ok' AND \"runouts_failed\" = 0", "0"),
        rule("part", "some scenarios do not stand", "\"status\" = 'ok' AND \"runouts_failed\" > 0", "1"),
        rule("failed", "failed path", "\"status\" <> 'ok'", "2"),
    ]
    .concat();
    let syms = [
        symbol("0", Geom::Line, (90, 90, 90), &[("line_width", "0.6")]),
        symbol("1", Geom::Line, (200, 60, 0), &[("line_width", "0.6")]),
        symbol("2", Geom::Line, (220, 0, 0), &[("line_width", "0.6"), ("line_style", "dash")]),
    ]
    .concat();
    let renderer = format!(
        "  <renderer-v2 type=\"RuleRenderer\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n    <rules key=\"root\">\n{rules}    </rules>\n    <symbols>\n{syms}    </symbols>\n  </renderer-v2>\n"
    );
    let text = "\"name\" || CASE WHEN \"status\" <> 'ok' THEN ' (failed: see paths.csv)' WHEN \"runouts_failed\" = 1 THEN ' (1 scenario does not stand)' WHEN \"runouts_failed\" > 1 THEN ' (' || \"runouts_failed\" || ' scenarios do not stand)' ELSE '' END";
    document(&renderer, &labels(text, true, 2, 10, 1.0, false))
}

/// Contour lines in brown: those of the atlas page's interval (by its
/// scale; outside the atlas, the overview's),
/// index contours heavier and labelled with their elevation along the line.
fn contours() -> Style {
    let shown = super::contours::shown_expression();
    let rule = |key: &str, label: &str, filter: String, symbol: &str| {
        format!("      <rule key=\"{key}\" symbol=\"{symbol}\" label=\"{label}\" filter=\"{}\"/>\n", xml(&filter))
    };
    let rules = [
        rule("index", "index contour", format!("({shown}) AND \"index\""), "0"),
        rule("contour", "contour", format!("({shown}) AND NOT \"index\""), "1"),
    ]
    .concat();
    let brown = (120, 85, 50);
    let syms = [
        symbol("0", Geom::Line, brown, &[("line_width", "0.3"), ("capstyle", "round")]),
        symbol("1", Geom::Line, brown, &[("line_width", "0.12"), ("capstyle", "round")]),
    ]
    .concat();
    let renderer = format!(
        "  <renderer-v2 type=\"RuleRenderer\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n    <rules key=\"root\">\n{rules}    </rules>\n    <symbols>\n{syms}    </symbols>\n  </renderer-v2>\n"
    );
    let labels = Labels {
        show: Some(format!("\"index\" AND ({shown})")),
        repeat_mm: 60.0,
        size_pt: 6.0,
        colour: "120,85,50,255",
        // On the line itself (QGIS's line placement flag 1).
        ..Labels::new("to_string(round(\"elev_m\"))", true, 2, 1, 0.0, false)
    };
    document(&renderer, &labels.xml())
}

/// What the expert gave: split points as dark crosses, beta lines in the
/// beta points' blue, labelled, range regions as dashed outlines labelled
/// with their range along the boundary.
fn given(layer: Layer) -> Style {
    match layer.geometry() {
        Geometry::Point => single(Geom::Marker, (40, 40, 40), &[("name", "cross2"), ("size", "3.2")], ""),
        Geometry::Line => single(
            Geom::Line,
            (0, 90, 200),
            &[("line_width", "0.8")],
            &labels("'beta line ' || \"line_id\" || ' (given)'", true, 2, 10, 1.0, false),
        ),
        _ => single(
            Geom::Fill,
            (120, 60, 160),
            &[
                ("color", "0,0,0,0"),
                ("outline_style", "dash"),
                ("outline_color", "120,60,160,255"),
                ("outline_width", "0.5"),
            ],
            &labels("'range ' || \"range\"", true, 2, 10, 1.0, false),
        ),
    }
}

/// Text for an XML attribute or element, single quotes too (QGIS
/// expressions quote with them).
pub(super) fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

/// The QML of a map layer of the run with these options; None for a layer
/// without a style.
pub fn qml(layer: Layer, opts: &OutputOptions, zones: &ZoneConfig) -> Option<String> {
    style(layer, opts, zones).map(|s| s.qml())
}

/// The style of a map layer of the run with these options.
pub fn style(layer: Layer, opts: &OutputOptions, zones: &ZoneConfig) -> Option<Style> {
    let class_labels = crate::io::output::layers::class_labels(layer, zones);
    let n = class_labels.len();
    let zone_colors = |swiss: bool| -> Vec<(u8, u8, u8)> {
        if swiss && n == 3 {
            SWISS.to_vec()
        } else {
            (0..n).map(|k| ramp(k, n)).collect()
        }
    };
    // Scenarios by rank, shortest run-out first (the legend's order).
    let mut by_rank: Vec<_> = opts.levels.iter().map(|l| (opts.rank(*l), l.label())).collect();
    by_rank.sort();
    let scenarios: Vec<String> = by_rank.into_iter().map(|(_, l)| l).collect();
    let shown = opts.map_scenario.label();
    let zones = |swiss, geom| by_scenario_and_class(&scenarios, &shown, &class_labels, &zone_colors(swiss), geom);
    // "p 0.99 · α = 27.9°" across each run-out line, above it, with what
    // of it does not stand and whether it lies on the path's extension.
    // Along the line, above it, running past its ends where it is longer
    // (run-out lines lie side by side, each label by its own); drawn even
    // where labels collide, so that no run-out line goes unnamed.
    let runout_label = Labels {
        every: true,
        ..Labels::new(
            &format!(
                "CASE WHEN {ON_THE_OVERVIEW} THEN \"path_id\" || ' ' || replace(\"scenario\", '=', ' ') ELSE replace(\"scenario\", '=', ' ') || ' · α = ' || format_number(\"alpha_deg\", 1) || '°' || {} END",
                runout_caveat()
            ),
            true,
            2,
            10,
            0.3,
            true,
        )
    }
    .xml();
    let pressure = layer.quantity() == Some(Quantity::Pressure);
    let fill_or_line = if layer.geometry() == Geometry::Polygon { Geom::Fill } else { Geom::Line };
    Some(match layer.styling() {
        Styling::Class => by_class(&class_labels, &zone_colors(pressure), fill_or_line),
        Styling::ScenarioAndClass => zones(pressure, fill_or_line),
        Styling::Scenario if layer.geometry() == Geometry::Point => by_scenario(&scenarios, Geom::Marker, "", "", None),
        // The band lies along the path: a broad stroke over the path's line,
        // unlabelled (the run-out line across it carries the label).
        Styling::Scenario if layer == Layer::RunoutBand => by_scenario(&scenarios, Geom::Line, "", "2.4", None),
        Styling::Scenario => by_scenario(&scenarios, Geom::Line, &runout_label, "0.9", Some(&not_standing())),
        Styling::BetaPoint => {
            single(Geom::Marker, (0, 90, 200), &[("name", "triangle")], &labels("name", false, 0, 0, 1.5, true))
        }
        Styling::Path => paths(),
        Styling::Given => given(layer),
        Styling::Contours => contours(),
        Styling::Extension => single(
            Geom::Line,
            (90, 90, 90),
            &[("line_width", "0.6"), ("line_style", "dash")],
            &labels("'extension, ' || format_number(\"extension_m\", 0) || ' m (not drawn)'", true, 2, 10, 1.0, false),
        ),
        Styling::Hillshade | Styling::Elevation | Styling::None => return None,
    })
}

/// The `layer_styles` table QGIS reads default styles from.
pub fn layer_styles(styles: &[(Layer, String)]) -> Table {
    let fields = [
        text("f_table_catalog"),
        text("f_table_schema"),
        text("f_table_name"),
        text("f_geometry_column"),
        text("styleName"),
        text("styleQML"),
        text("styleSLD"),
        boolean("useAsDefault"),
        text("description"),
        text("owner"),
        text("ui"),
        // Fixed, so that the same inputs give a byte-identical GeoPackage.
        timestamp("update_time"),
    ];
    let mut t = Table::new("layer_styles", &fields, None);
    for (layer, qml) in styles {
        t.push(
            vec![
                "".into(),
                "".into(),
                layer.name().into(),
                "geom".into(),
                layer.name().into(),
                qml.clone().into(),
                "".into(),
                true.into(),
                "runout default style".into(),
                "".into(),
                "".into(),
                super::gpkg::FIXED_DATE.into(),
            ],
            None,
        );
    }
    t
}
