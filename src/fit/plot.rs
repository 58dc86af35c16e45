//! The run-out ratios on Gumbel paper: sorted ratio against the reduced
//! variate -ln(-ln p) of its plotting position, with the fitted line.

use super::stats::{reduced_variate, LeastSquaresFit};
use std::fmt::Write;

const W: f64 = 680.0;
const H: f64 = 460.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 70.0;
const BOTTOM: f64 = 55.0;

fn nice_step(range: f64) -> f64 {
    let raw = range / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag)
}

pub fn gumbel_paper(fit: &LeastSquaresFit) -> String {
    let pts: Vec<(f64, f64)> = fit.points.iter().map(|&(p, x)| (reduced_variate(p), x)).collect();
    let (mut y0, mut y1) = (-2.0f64, 5.0f64);
    for &(y, _) in &pts {
        y0 = y0.min(y.floor());
        y1 = y1.max(y.ceil());
    }
    let line_x = |y: f64| fit.u + fit.b * y;
    let xs = pts.iter().map(|p| p.1).chain([line_x(y0), line_x(y1)]);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let step = nice_step((hi - lo).max(1e-6));
    let (x0, x1) = ((lo / step).floor() * step, (hi / step).ceil() * step);
    let px = |y: f64| LEFT + (y - y0) / (y1 - y0) * (W - LEFT - RIGHT);
    let py = |x: f64| H - BOTTOM - (x - x0) / (x1 - x0) * (H - TOP - BOTTOM);

    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" viewBox=\"0 0 {W} {H}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"{W}\" height=\"{H}\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">Run-out ratio on Gumbel paper: u = {:.4}, b = {:.4}, N = {}, r = {:.4}</text>",
        W / 2.0,
        fit.u,
        fit.b,
        fit.n,
        fit.r
    );
    // Frame, grid and axes.
    let _ = writeln!(
        s,
        "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>",
        W - LEFT - RIGHT,
        H - TOP - BOTTOM
    );
    let mut y = y0;
    while y <= y1 + 1e-9 {
        let _ = writeln!(
            s,
            "<line x1=\"{0:.1}\" y1=\"{TOP}\" x2=\"{0:.1}\" y2=\"{1}\" stroke=\"#ddd\"/><text x=\"{0:.1}\" y=\"{2}\" text-anchor=\"middle\">{3}</text>",
            px(y),
            H - BOTTOM,
            H - BOTTOM + 16.0,
            y
        );
        y += 1.0;
    }
    let mut x = x0;
    while x <= x1 + 1e-9 {
        let _ = writeln!(
            s,
            "<line x1=\"{LEFT}\" y1=\"{0:.1}\" x2=\"{1}\" y2=\"{0:.1}\" stroke=\"#ddd\"/><text x=\"{2}\" y=\"{3:.1}\" text-anchor=\"end\">{4}</text>",
            py(x),
            W - RIGHT,
            LEFT - 6.0,
            py(x) + 4.0,
            format_tick(x, step)
        );
        x += step;
    }
    // Probability scale along the top.
    for p in [0.1, 0.5, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995] {
        let y = reduced_variate(p);
        if y >= y0 && y <= y1 {
            let _ = writeln!(
                s,
                "<line x1=\"{0:.1}\" y1=\"{TOP}\" x2=\"{0:.1}\" y2=\"{1}\" stroke=\"#333\"/><text x=\"{0:.1}\" y=\"{2}\" text-anchor=\"middle\">{p}</text>",
                px(y),
                TOP - 5.0,
                TOP - 9.0
            );
        }
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">non-exceedance probability p</text>",
        W / 2.0,
        TOP - 28.0
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">reduced variate -ln(-ln p), p = i / (N + 1)</text>",
        W / 2.0,
        H - 12.0
    );
    let _ = writeln!(
        s,
        "<text x=\"16\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {0})\">run-out ratio dx / X_beta</text>",
        H / 2.0
    );
    // The fitted line and the points.
    let _ = writeln!(
        s,
        "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#c00\" stroke-width=\"1.5\"/>",
        px(y0),
        py(line_x(y0)),
        px(y1),
        py(line_x(y1))
    );
    for (y, x) in pts {
        let _ = writeln!(s, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"#05c\"/>", px(y), py(x));
    }
    s.push_str("</svg>\n");
    s
}

fn format_tick(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize + 1;
    let t = format!("{v:.decimals$}");
    let t = t.trim_end_matches('0').trim_end_matches('.').to_string();
    if t == "-0" {
        "0".into()
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::stats::{least_squares, weibull_position};
    use crate::runout::gumbel::Gumbel;

    #[test]
    fn the_plot_holds_every_point_and_the_line() {
        let g = Gumbel { u: 0.14, b: 0.08 };
        let x: Vec<f64> =
            (1..=30).map(|i| g.quantile(weibull_position(i, 30)) + 0.01 * ((i * 7 % 5) as f64 - 2.0)).collect();
        let fit = least_squares(&x).unwrap();
        let svg = gumbel_paper(&fit);
        assert_eq!(svg.matches("<circle").count(), 30);
        assert_eq!(svg.matches("stroke=\"#c00\"").count(), 1);
        assert!(svg.contains(&format!("u = {:.4}, b = {:.4}, N = 30", fit.u, fit.b)));
        assert_eq!(svg.matches('<').count(), svg.matches('>').count());
        // Kept for a look: target/fit_gumbel_example.svg.
        let _ = std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/target/fit_gumbel_example.svg"), &svg);
    }
}
