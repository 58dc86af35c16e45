//! QGIS styles (QML) for the map layers, so that they open styled: written
//! beside each GeoJSON file (QGIS loads `name.qml` with `name.geojson`) and
//! into the GeoPackage's `layer_styles` table (QGIS's default style there).

use super::table::{boolean, text, Table};

/// Colours for ordered classes, light to dark (RGB).
const RAMP: [(u8, u8, u8); 6] =
    [(255, 255, 178), (254, 217, 118), (254, 178, 76), (253, 141, 60), (240, 59, 32), (189, 0, 38)];
/// The Swiss hazard colours for three pressure classes.
const SWISS: [(u8, u8, u8); 3] = [(255, 230, 0), (0, 112, 255), (230, 0, 0)];

fn ramp(k: usize, count: usize) -> (u8, u8, u8) {
    if count <= 1 {
        return RAMP[RAMP.len() - 1];
    }
    RAMP[(k * (RAMP.len() - 1) + (count - 1) / 2) / (count - 1)]
}

#[derive(Clone, Copy)]
enum Geom {
    Line,
    Fill,
    Marker,
}

fn symbol(name: &str, geom: Geom, (r, g, b): (u8, u8, u8), extra: &[(&str, &str)]) -> String {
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
                ("outline_color".into(), format!("{r},{g},{b},255")),
                ("outline_width".into(), "0.3".into()),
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
    props.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
    let props: String = props.iter().map(|(k, v)| format!("          <prop k=\"{k}\" v=\"{v}\"/>\n")).collect();
    format!(
        "      <symbol type=\"{kind}\" name=\"{name}\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\">\n        <layer class=\"{class}\" enabled=\"1\" locked=\"0\" pass=\"0\">\n{props}        </layer>\n      </symbol>\n"
    )
}

fn document(renderer: &str, labels: &str) -> String {
    format!(
        "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n<qgis version=\"3.28.0\" styleCategories=\"Symbology|Labeling\">\n{renderer}{labels}</qgis>\n"
    )
}

/// A style that colours features by their `class_index`, one category per
/// class, labelled with the class names.
fn categorized(labels: &[String], colors: &[(u8, u8, u8)], geom: Geom) -> String {
    let cats: String = labels
        .iter()
        .enumerate()
        .map(|(k, l)| format!("      <category value=\"{k}\" symbol=\"{k}\" label=\"{}\" render=\"true\"/>\n", xml(l)))
        .collect();
    let syms: String = colors.iter().enumerate().map(|(k, c)| symbol(&k.to_string(), geom, *c, &[])).collect();
    let renderer = format!(
        "  <renderer-v2 type=\"categorizedSymbol\" attr=\"class_index\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n    <categories>\n{cats}    </categories>\n    <symbols>\n{syms}    </symbols>\n  </renderer-v2>\n"
    );
    document(&renderer, "")
}

fn single(geom: Geom, color: (u8, u8, u8), extra: &[(&str, &str)], label_field: Option<&str>) -> String {
    let renderer = format!(
        "  <renderer-v2 type=\"singleSymbol\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\">\n    <symbols>\n{}    </symbols>\n  </renderer-v2>\n",
        symbol("0", geom, color, extra)
    );
    let labels = label_field.map_or(String::new(), |f| {
        format!(
            "  <labeling type=\"simple\">\n    <settings calloutType=\"simple\">\n      <text-style fieldName=\"{f}\" isExpression=\"0\" fontSize=\"8\" textColor=\"35,35,35,255\"/>\n      <placement placement=\"1\" dist=\"1\"/>\n    </settings>\n  </labeling>\n"
        )
    });
    document(&renderer, &labels)
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The QML of a layer, for the class labels of its zones where it has them.
pub fn qml(layer: &str, class_labels: &[String]) -> Option<String> {
    let n = class_labels.len();
    let zone_colors = |swiss: bool| -> Vec<(u8, u8, u8)> {
        if swiss && n == 3 {
            SWISS.to_vec()
        } else {
            (0..n).map(|k| ramp(k, n)).collect()
        }
    };
    Some(match layer {
        "speed_zones" => categorized(class_labels, &zone_colors(false), Geom::Line),
        "pressure_zones" => categorized(class_labels, &zone_colors(true), Geom::Line),
        "speed_zone_polygons" => categorized(class_labels, &zone_colors(false), Geom::Fill),
        "pressure_zone_polygons" => categorized(class_labels, &zone_colors(true), Geom::Fill),
        "runout_lines" => single(Geom::Line, (20, 20, 20), &[("line_style", "dash")], None),
        "runout_points" => single(Geom::Marker, (230, 0, 0), &[], None),
        "beta_points" => single(Geom::Marker, (0, 90, 200), &[("name", "triangle")], Some("name")),
        "paths" => single(Geom::Line, (90, 90, 90), &[("line_width", "0.6")], Some("name")),
        _ => return None,
    })
}

/// The `layer_styles` table QGIS reads default styles from.
pub fn layer_styles(styles: &[(&str, String)]) -> Table {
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
        text("update_time"),
    ];
    let mut t = Table::new("layer_styles", &fields, None);
    for (layer, qml) in styles {
        t.push(
            vec![
                "".into(),
                "".into(),
                (*layer).into(),
                "geom".into(),
                (*layer).into(),
                qml.clone().into(),
                "".into(),
                true.into(),
                "runout default style".into(),
                "".into(),
                "".into(),
                "2000-01-01T00:00:00Z".into(),
            ],
            None,
        );
    }
    t
}
