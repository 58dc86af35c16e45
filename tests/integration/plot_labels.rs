//! The long-profile plots' labels cover no drawn line or marker, checked on
//! the geometry of the SVG files the runs write: every text placed on a
//! chart (beta point, release point, split point) and the legend's box
//! against every polyline, line and circle, on the bundled samples with
//! their own jobs, extended into the run-out zone, and with six scenarios.

use crate::common::{run, s};
use std::path::{Path, PathBuf};

type Box2 = (f64, f64, f64, f64);
/// A drawn segment (pixels) and what it belongs to.
type Segment = ((f64, f64), (f64, f64), String);

/// A text's box from its baseline point and anchor: DejaVu Sans's mean
/// glyph (0.6 of its size, 12 px here) and its ascent and descent.
fn text_box(x: f64, y: f64, anchor: &str, chars: usize) -> Box2 {
    let w = 0.6 * 12.0 * chars as f64;
    let x0 = match anchor {
        "end" => x - w,
        "middle" => x - w / 2.0,
        _ => x,
    };
    (x0, y - 0.75 * 12.0, x0 + w, y + 0.2 * 12.0)
}

/// Does the segment pass through the box? Sampled finely: a label's box
/// is at least 9 px tall.
fn crosses(a: (f64, f64), b: (f64, f64), bx: Box2) -> bool {
    (0..=200).any(|k| {
        let t = k as f64 / 200.0;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        x > bx.0 && x < bx.2 && y > bx.1 && y < bx.3
    })
}

fn num(n: roxmltree::Node, a: &str) -> f64 {
    n.attribute(a).unwrap_or_else(|| panic!("{a} of {n:?}")).parse().unwrap()
}

/// What in one plot crosses what: "label crosses line" findings.
fn crossings(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let mut segments: Vec<Segment> = Vec::new();
    let mut boxes: Vec<(Box2, String)> = Vec::new();
    let mut legend: Vec<Box2> = Vec::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        match n.tag_name().name() {
            "polyline" => {
                let pts: Vec<(f64, f64)> = n
                    .attribute("points")
                    .unwrap()
                    .split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect();
                for w in pts.windows(2) {
                    segments.push((w[0], w[1], "a polyline".into()));
                }
            }
            // Grid lines are drawn pale under everything: not obstacles.
            "line" if n.attribute("stroke") != Some("#e3e3e3") => {
                segments.push(((num(n, "x1"), num(n, "y1")), (num(n, "x2"), num(n, "y2")), "a line".into()));
            }
            "circle" => {
                let (x, y, r) = (num(n, "cx"), num(n, "cy"), num(n, "r"));
                for (a, b) in [((x - r, y), (x + r, y)), ((x, y - r), (x, y + r))] {
                    segments.push((a, b, format!("the marker at ({x:.0}, {y:.0})")));
                }
            }
            // The legend: a white box with a frame (the page behind has none).
            "rect" if n.attribute("fill") == Some("white") && n.attribute("stroke").is_some() => {
                legend.push((num(n, "x"), num(n, "y"), num(n, "x") + num(n, "width"), num(n, "y") + num(n, "height")));
            }
            // The labels placed on a chart carry their own colour.
            "text" if n.attribute("fill").is_some() => {
                let text = n.text().unwrap_or_default();
                let b = text_box(num(n, "x"), num(n, "y"), n.attribute("text-anchor").unwrap(), text.chars().count());
                boxes.push((b, format!("label {text:?}")));
            }
            _ => {}
        }
    }
    let inside = |p: (f64, f64), b: Box2| p.0 >= b.0 && p.0 <= b.2 && p.1 >= b.1 && p.1 <= b.3;
    for l in &legend {
        // The legend's own line samples lie inside it.
        segments.retain(|(a, b, _)| !(inside(*a, *l) && inside(*b, *l)));
        boxes.push((*l, "the legend".into()));
    }
    let mut found = Vec::new();
    for (b, what) in &boxes {
        for (p, q, line) in &segments {
            if crosses(*p, *q, *b) {
                found.push(format!("{what} crosses {line} from ({:.0}, {:.0}) to ({:.0}, {:.0})", p.0, p.1, q.0, q.1));
            }
        }
    }
    found
}

fn plots(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("profiles")).unwrap().map(|e| e.unwrap().path()).collect();
    v.sort();
    v
}

#[test]
fn no_plot_label_crosses_a_line_or_a_marker() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples");
    let tmp = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 6] = [
        ("avakot/runout.toml", &[]),
        ("avakot/runout-beta-line.toml", &[]),
        ("avakot/runout-gumbel.toml", &[]),
        ("avagar/runout.toml", &[]),
        ("avagar/runout-gumbel.toml", &[]),
        (
            "avagar/runout-gumbel.toml",
            &[
                "--extend-runout",
                "600",
                "--p",
                "0.5",
                "--p",
                "0.6",
                "--p",
                "0.7",
                "--p",
                "0.8",
                "--p",
                "0.9",
                "--p",
                "0.95",
            ],
        ),
    ];
    let mut checked = 0;
    let mut found = Vec::new();
    for (k, (job, extra)) in cases.iter().enumerate() {
        let out = tmp.path().join(k.to_string());
        let job_file = root.join(job);
        let mut args = vec![s(&job_file)];
        args.extend_from_slice(extra);
        let r = run(&out, &args);
        assert!(r.code == 0 || r.code == 2, "{job}: {}", r.stderr);
        for plot in plots(&out) {
            let svg = std::fs::read_to_string(&plot).unwrap();
            assert!(svg.contains("fill=\"#0057c8\""), "{}: the beta point is labelled", plot.display());
            checked += 1;
            found.extend(crossings(&svg).into_iter().map(|f| format!("{job} {:?}: {f}", plot.file_name().unwrap())));
        }
    }
    assert!(checked >= 10, "{checked} plots");
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// The check itself finds a label that a line crosses.
#[test]
fn a_label_under_a_line_is_found() {
    let svg = "<svg xmlns=\"http://www.w3.org/2000/svg\"><polyline points=\"0,100 400,100\"/><text x=\"10\" y=\"104\" text-anchor=\"start\" fill=\"#0057c8\">beta = 35.6°</text></svg>";
    let found = crossings(svg);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("label \"beta = 35.6°\" crosses a polyline"), "{found:?}");
    let clear = svg.replace("y=\"104\"", "y=\"90\"");
    assert!(crossings(&clear).is_empty());
}
