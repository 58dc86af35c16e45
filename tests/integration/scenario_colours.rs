//! One colour per scenario everywhere: the run-out lines' style on the map,
//! the plot's legend, the atlas table's cells (runout.qgs's conditional
//! styles) and report.html's marks give each scenario the same colour, and
//! no two scenarios of a run share one.

use crate::common::{run, s};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// "#rrggbb" of "r,g,b,a".
fn hex(rgba: &str) -> String {
    let v: Vec<u8> = rgba.split(',').take(3).map(|x| x.trim().parse::<u8>().unwrap()).collect();
    format!("#{:02x}{:02x}{:02x}", v[0], v[1], v[2])
}

fn between<'a>(s: &'a str, start: &str, end: &str) -> Vec<&'a str> {
    s.split(start).skip(1).map(|p| &p[..p.find(end).unwrap()]).collect()
}

#[test]
fn each_scenario_has_one_colour_in_map_plot_table_and_report() {
    let tmp = tempfile::tempdir().unwrap();
    let job = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout-gumbel.toml");
    let r = run(&tmp.path().join("out"), &[s(&job)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let scenarios = ["p=0.5", "p=0.8", "p=0.9", "p=0.95"];

    // The map: categories of scenario_rank (1 = p=0.5), each a symbol.
    let qml = std::fs::read_to_string(r.out.join("runout_lines.qml")).unwrap();
    let mut map = BTreeMap::new();
    for cat in between(&qml, "<category ", "/>") {
        let value: usize = between(cat, "value=\"", "\"")[0].parse().unwrap();
        let symbol = between(cat, "symbol=\"", "\"")[0];
        let block = qml.split(&format!("name=\"{symbol}\" alpha")).nth(1).unwrap();
        let colour = between(block, "<prop k=\"line_color\" v=\"", "\"")[0];
        map.insert(scenarios[value - 1].to_string(), hex(colour));
    }
    assert_eq!(map.len(), 4, "{map:?}");

    // The plot of Gar23 (every scenario placed): its legend's lines.
    let svg = std::fs::read_to_string(r.out.join("profiles/Gar23.svg")).unwrap();
    let mut plot = BTreeMap::new();
    for entry in svg.split("stroke-width=\"2\"/>").collect::<Vec<_>>().windows(2) {
        let colour = between(entry[0], "stroke=\"", "\"").pop().unwrap().to_string();
        // The sample's name: the next text.
        let Some(at) = entry[1].find("<text") else { continue };
        let text = &entry[1][at..];
        let text = &text[text.find('>').unwrap() + 1..text.find("</text>").unwrap()];
        if text.starts_with("p=") {
            plot.insert(text.to_string(), colour);
        }
    }
    assert_eq!(plot, map, "plot against map");

    // The atlas table: a conditional style per rank.
    let qgs = std::fs::read_to_string(r.out.join("runout.qgs")).unwrap();
    let mut table = BTreeMap::new();
    for style in between(&qgs, "<style rule=\"&quot;scenario_rank&quot; = ", "/>") {
        let rank: usize = style[..style.find('"').unwrap()].parse().unwrap();
        table.insert(scenarios[rank - 1].to_string(), between(style, "background_color=\"", "\"")[0].to_string());
    }
    assert_eq!(table, map, "atlas table against map");

    // report.html: the mark before each scenario's name.
    let html = std::fs::read_to_string(r.out.join("report.html")).unwrap();
    let mut report = BTreeMap::new();
    for mark in between(&html, "<span style=\"color:", "</td>") {
        let colour = &mark[..7];
        let name = mark.rsplit("</span> ").next().unwrap();
        let old = report.insert(name.to_string(), colour.to_string());
        assert!(old.is_none() || old.as_deref() == Some(colour), "{name}: two colours in the report");
    }
    assert_eq!(report, map, "report against map");

    let distinct: std::collections::HashSet<&String> = map.values().collect();
    assert_eq!(distinct.len(), 4, "four scenarios, four colours: {map:?}");
}
