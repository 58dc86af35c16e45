//! The run-out ratios on Gumbel paper: sorted ratio against the reduced
//! variate -ln(-ln p) of its plotting position, with the fitted line and,
//! where the fit was bootstrapped, the band of x_p's 95 % intervals.

use crate::io::output::svg::{Axis, Chart};
use crate::science::calibration::{reduced_variate, Interval, LeastSquaresFit};

/// The probabilities at which the plot's band is drawn (the band's
/// intervals are bootstrapped at these).
pub const BAND_PROBABILITIES: [f64; 12] = [0.2, 0.35, 0.5, 0.65, 0.8, 0.87, 0.9, 0.93, 0.95, 0.97, 0.98, 0.99];

/// The plot; `band`: x_p's intervals, (p, interval), ascending in p.
pub fn gumbel_paper(fit: &LeastSquaresFit, band: &[(f64, Interval)]) -> String {
    let pts: Vec<(f64, f64)> = fit.points.iter().map(|&(p, x)| (reduced_variate(p), x)).collect();
    let (mut y0, mut y1) = (-2.0f64, 5.0f64);
    for &(y, _) in &pts {
        y0 = y0.min(y.floor());
        y1 = y1.max(y.ceil());
    }
    let line_x = |y: f64| fit.u + fit.b * y;
    let band: Vec<(f64, Interval)> =
        band.iter().map(|&(p, i)| (reduced_variate(p), i)).filter(|(y, _)| *y >= y0 && *y <= y1).collect();
    let xs =
        pts.iter().map(|p| p.1).chain([line_x(y0), line_x(y1)]).chain(band.iter().flat_map(|(_, i)| [i.low, i.high]));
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
    if band.len() >= 2 {
        let outline: Vec<String> = band
            .iter()
            .map(|(y, i)| (*y, i.low))
            .chain(band.iter().rev().map(|(y, i)| (*y, i.high)))
            .map(|(y, x)| format!("{:.1},{:.1}", c.px(y), c.py(x)))
            .collect();
        c.raw(&format!(
            "<polygon points=\"{}\" fill=\"#c00\" fill-opacity=\"0.15\" stroke=\"none\"/>",
            outline.join(" ")
        ));
        let (y, _) = band[band.len() - 1];
        // At the band's right end, as low as the band's lowest point: the
        // band rises to the right, so this lies below it, clear of the
        // points (which lie about the line) and of the probability scale.
        let lowest = band.iter().map(|(_, i)| i.low).fold(f64::INFINITY, f64::min);
        c.text(c.px(y), c.py(lowest), "end", "fill=\"#900\"", "shaded: 95 % interval of x_p (bootstrap)");
    }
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
        let band = crate::science::calibration::bootstrap(&x, &BAND_PROBABILITIES, 300, 1).unwrap().x_p;
        let svg = gumbel_paper(&fit, &band);
        assert_eq!(svg.matches("<polygon").count(), 1, "the band");
        assert_eq!(gumbel_paper(&fit, &[]).matches("<polygon").count(), 0);
        assert_eq!(svg.matches("<circle").count(), 30);
        assert_eq!(svg.matches("stroke=\"#c00\"").count(), 1);
        assert!(svg.contains(&format!("u = {:.4}, b = {:.4}, N = 30", fit.u, fit.b)));
        assert_eq!(svg.matches('<').count(), svg.matches('>').count());
        // Kept for a look: target/fit_gumbel_example.svg.
        let _ = std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/target/fit_gumbel_example.svg"), &svg);
    }
}
