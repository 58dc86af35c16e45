//! The run-out ratios on Gumbel paper: sorted ratio against the reduced
//! variate -ln(-ln p) of its plotting position, with the fitted line.

use crate::io::output::svg::{Axis, Chart};
use crate::science::calibration::{reduced_variate, LeastSquaresFit};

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
    let mut c =
        Chart::new(680.0, 460.0, [70.0, 20.0, 70.0, 55.0], Axis { lo: y0, hi: y1, step: 1.0 }, Axis::nice(lo, hi, 6.0));
    c.grid("reduced variate -ln(-ln p), p = i / (N + 1)", "run-out ratio dx / X_beta");
    // Probability scale along the top.
    let top = c.top;
    for p in [0.1, 0.5, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995] {
        let y = reduced_variate(p);
        if y >= y0 && y <= y1 {
            let x = c.px(y);
            c.raw(&format!(
                "<line x1=\"{x:.1}\" y1=\"{top:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#333\"/>",
                top - 5.0
            ));
            c.text(x, top - 9.0, "middle", "", &p.to_string());
        }
    }
    c.text(c.width / 2.0, top - 28.0, "middle", "", "non-exceedance probability p");
    c.polyline([(y0, line_x(y0)), (y1, line_x(y1))], "stroke=\"#c00\" stroke-width=\"1.5\"");
    for (y, x) in pts {
        c.circle(y, x, 3.0, "#05c");
    }
    c.finish(&format!(
        "Run-out ratio on Gumbel paper: u = {:.4}, b = {:.4}, N = {}, r = {:.4}",
        fit.u, fit.b, fit.n, fit.r
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::calibration::{least_squares, weibull_position};
    use crate::science::runout::gumbel::Gumbel;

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
