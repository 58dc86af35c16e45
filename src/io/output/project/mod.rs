//! The QGIS project of a run, `runout.qgs`: the DEM's hillshade multiplied
//! over its colours, the run's layers from runout.gpkg in groups with their
//! styles, and a print layout whose atlas gives an overview page and then
//! one A4 landscape page per path (`layout`). Every source is relative to
//! the project, so the folder can be moved.

mod input;
mod layout;
mod sources;
mod terrain;

pub use input::{id, ProjectInput, RunFacts};
pub use layout::LAYOUT_NAME;

/// The project's file in a run folder.
pub const PROJECT_FILE: &str = "runout.qgs";
pub use sources::{relative_source, relative_vrt};

use crate::io::output::layer::{Geometry, Layer, ZONES_GROUP};
use crate::io::output::options::OutputOptions;
use crate::io::output::style::{self, xml, Style};
use input::{shown, spatialrefsys, srs};
use layout::layout;
use std::fmt::Write;

/// The layers this run has, in tree order.
fn layers(input: &ProjectInput) -> Vec<Layer> {
    Layer::ALL.into_iter().filter(|l| l.from_dem() || input.layers.contains(l)).collect()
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
        Layer::Hillshade => head("raster", "") + &terrain::hillshade() + "    </maplayer>\n",
        Layer::Elevation => head("raster", "") + &terrain::elevation(input.facts.elevation) + "    </maplayer>\n",
        // The atlas table's scenario cells in the scenario's colour.
        Layer::Runout => {
            head("vector", " geometry=\"No geometry\" wkbType=\"NoGeometry\"")
                + &scenario_cells(input.opts)
                + &aliases()
                + "    </maplayer>\n"
        }
        _ => {
            let (geometry, wkb) = geometry_of(l);
            let st: Style = style::style(l, input.opts, input.zones)
                .unwrap_or(Style { renderer: String::new(), labeling: String::new() });
            let extra =
                format!(" geometry=\"{geometry}\" wkbType=\"{wkb}\" labelsEnabled=\"{}\"", st.labels_enabled() as u8);
            let opacity = l.opacity();
            head("vector", &extra)
                + &st.renderer
                + &st.labeling
                + &aliases()
                + &format!("      <layerOpacity>{opacity}</layerOpacity>\n    </maplayer>\n")
        }
    }
}

/// Every column's alias (QGIS takes those of the layer's fields).
fn aliases() -> String {
    let list: String = crate::io::output::layers::ALIASES
        .iter()
        .map(|(field, words)| format!("        <alias field=\"{field}\" name=\"{}\"/>\n", xml(words)))
        .collect();
    format!("      <aliases>\n{list}      </aliases>\n")
}

/// Conditional styles of the `runout` table: each scenario's cell in its
/// colour, in the atlas table as in QGIS's attribute table.
fn scenario_cells(opts: &OutputOptions) -> String {
    let n = opts.levels.len();
    let styles: String = (1..=n)
        .map(|rank| {
            format!(
                "          <style rule=\"{}\" name=\"scenario {rank}\" background_color=\"{}\" background_color_alpha=\"255\" text_color=\"#ffffff\" text_color_alpha=\"255\"><font description=\"DejaVu Sans,6,-1,5,75,0,0,0,0,0\" style=\"\"/></style>\n",
                xml(&format!("\"scenario_rank\" = {rank}")),
                crate::io::output::palette::scenario_hex(rank, n)
            )
        })
        .collect();
    format!("      <conditionalstyles>\n        <rowstyles/>\n        <fieldstyles>\n          <fieldstyle fieldname=\"scenario\">\n{styles}          </fieldstyle>\n        </fieldstyles>\n      </conditionalstyles>\n")
}

/// Project variables, read by the layout's text: (name, value).
fn variables(input: &ProjectInput) -> String {
    let vars = [("runout_run_time", input.facts.time_utc.as_str()), ("runout_version", env!("CARGO_PKG_VERSION"))];
    let (names, values): (String, String) =
        vars.iter().map(|(n, v)| (format!("<value>{}</value>", xml(n)), format!("<value>{}</value>", xml(v)))).unzip();
    format!("    <Variables>\n      <variableNames type=\"QStringList\">{names}</variableNames>\n      <variableValues type=\"QStringList\">{values}</variableValues>\n    </Variables>\n")
}

/// The project's XML.
pub fn project(input: &ProjectInput) -> String {
    let list = layers(input);
    let maplayers: String = list.iter().map(|l| map_layer(*l, input)).collect();
    format!(
        "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n<qgis version=\"3.22.0\" projectname=\"{title}\">\n  <homePath path=\"\"/>\n  <title>{title}</title>\n  <projectCrs>\n    {crs}\n  </projectCrs>\n{tree}  <projectlayers>\n{maplayers}  </projectlayers>\n  <properties>\n    <Paths>\n      <Absolute type=\"bool\">false</Absolute>\n    </Paths>\n    <SpatialRefSys>\n      <ProjectionsEnabled type=\"int\">1</ProjectionsEnabled>\n    </SpatialRefSys>\n{variables}  </properties>\n{layout}</qgis>\n",
        title = xml(input.title),
        crs = spatialrefsys(input.crs_wkt),
        tree = layer_tree(input, &list),
        variables = variables(input),
        layout = layout(input, &list),
    )
}
