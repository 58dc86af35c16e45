//! Fitting a mountain range's run-out distribution (docs/science.md section 2) and
//! an alpha-beta regression (section 3) to observed extreme run-outs.

use crate::science::runout::gumbel::Gumbel;

/// Weibull plotting position of rank i (1-based) of n: i / (n + 1).
pub fn weibull_position(i: usize, n: usize) -> f64 {
    i as f64 / (n as f64 + 1.0)
}

/// Gumbel reduced variate of a non-exceedance probability: -ln(-ln p).
pub fn reduced_variate(p: f64) -> f64 {
    -(-p.ln()).ln()
}

/// The paper's fit: sorted ratios against their reduced variates, the line
/// `x = u - b ln(-ln p)` by least squares.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LeastSquaresFit {
    pub u: f64,
    pub b: f64,
    pub n: usize,
    /// Correlation of sorted ratio with reduced variate.
    pub r: f64,
    /// Sorted ratios with their plotting positions (p_i, ratio_i).
    #[serde(skip)]
    pub points: Vec<(f64, f64)>,
}

pub fn least_squares(ratios: &[f64]) -> Option<LeastSquaresFit> {
    let n = ratios.len();
    if n < 2 {
        return None;
    }
    let mut sorted = ratios.to_vec();
    sorted.sort_by(f64::total_cmp);
    let points: Vec<(f64, f64)> = sorted.iter().enumerate().map(|(k, &x)| (weibull_position(k + 1, n), x)).collect();
    let ys: Vec<f64> = points.iter().map(|p| reduced_variate(p.0)).collect();
    let line = linear(&ys, &sorted)?;
    Some(LeastSquaresFit { u: line.intercept, b: line.slope, n, r: line.r, points })
}

/// A straight line fitted by least squares, with its correlation and the
/// standard deviation of the residuals (n - 2 degrees of freedom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    pub slope: f64,
    pub intercept: f64,
    pub r: f64,
    pub sd: f64,
}

pub fn linear(x: &[f64], y: &[f64]) -> Option<Line> {
    let n = x.len() as f64;
    if x.len() < 2 || x.len() != y.len() {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|v| (v - my).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    if sxx == 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let r = if syy > 0.0 { sxy / (sxx * syy).sqrt() } else { 1.0 };
    let rss: f64 = x.iter().zip(y).map(|(a, b)| (b - intercept - slope * a).powi(2)).sum();
    let sd = if x.len() > 2 { (rss / (n - 2.0)).sqrt() } else { 0.0 };
    Some(Line { slope, intercept, r, sd })
}

/// The maximum-likelihood Gumbel fit (the textbook estimator): b solves
/// `b = mean(x) - sum(x e^(-x/b)) / sum(e^(-x/b))`, then
/// `u = -b ln(mean(e^(-x/b)))`.
pub fn maximum_likelihood(x: &[f64]) -> Option<Gumbel> {
    let n = x.len() as f64;
    if x.len() < 2 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n;
    let min = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    if sd == 0.0 {
        return None;
    }
    // Shifted by the minimum so that the exponentials cannot overflow.
    let weights = |b: f64| x.iter().map(move |&v| (-(v - min) / b).exp());
    let g = |b: f64| {
        let (sw, swx) = weights(b).zip(x).fold((0.0, 0.0), |(a, c), (w, &v)| (a + w, c + w * v));
        b - mean + swx / sw
    };
    // g rises through zero once: bracket it, then bisect.
    let (mut lo, mut hi) = (sd * 1e-3, sd * 10.0);
    if g(lo) > 0.0 || g(hi) < 0.0 {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let b = 0.5 * (lo + hi);
    let u = min - b * (weights(b).sum::<f64>() / n).ln();
    Some(Gumbel { u, b })
}

/// Goodness of fit of a Gumbel distribution to a sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GoodnessOfFit {
    /// Kolmogorov-Smirnov statistic D: the largest gap between the sample's
    /// and the fitted distribution function.
    pub ks_d: f64,
    /// Its asymptotic p-value (approximate, and optimistic, since the
    /// parameters were fitted to the same sample).
    pub ks_p: f64,
    /// Anderson-Darling statistic A^2.
    pub anderson_darling: f64,
}

pub fn goodness_of_fit(x: &[f64], g: &Gumbel) -> GoodnessOfFit {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len() as f64;
    let f: Vec<f64> = s.iter().map(|&v| g.cdf(v).clamp(1e-300, 1.0 - 1e-16)).collect();
    let ks_d =
        f.iter().enumerate().map(|(i, &fi)| ((i as f64 + 1.0) / n - fi).max(fi - i as f64 / n)).fold(0.0, f64::max);
    let ad: f64 = (0..s.len()).map(|i| (2.0 * i as f64 + 1.0) * (f[i].ln() + (1.0 - f[s.len() - 1 - i]).ln())).sum();
    GoodnessOfFit { ks_d, ks_p: kolmogorov_p(ks_d, s.len()), anderson_darling: -n - ad / n }
}

/// P(D > d) for the Kolmogorov distribution, with Stephens' small-sample
/// correction of the argument.
fn kolmogorov_p(d: f64, n: usize) -> f64 {
    let sn = (n as f64).sqrt();
    let lambda = (sn + 0.12 + 0.11 / sn) * d;
    if lambda < 0.2 {
        return 1.0;
    }
    let sum: f64 = (1..=100)
        .map(|k| (if k % 2 == 1 { 2.0 } else { -2.0 }) * (-2.0 * (k * k) as f64 * lambda * lambda).exp())
        .sum();
    sum.clamp(0.0, 1.0)
}

/// Least squares with several predictors: `y = c0 x0 + c1 x1 + ... + c`,
/// returning the coefficients (intercept last), the residual SD and R.
pub fn multiple(xs: &[Vec<f64>], y: &[f64]) -> Option<(Vec<f64>, f64, f64)> {
    let n = y.len();
    let k = xs.len() + 1;
    if n <= k {
        return None;
    }
    let row = |i: usize| xs.iter().map(|c| c[i]).chain(std::iter::once(1.0)).collect::<Vec<f64>>();
    let mut a = vec![vec![0.0; k + 1]; k];
    for i in 0..n {
        let r = row(i);
        for p in 0..k {
            for q in 0..k {
                a[p][q] += r[p] * r[q];
            }
            a[p][k] += r[p] * y[i];
        }
    }
    // Gauss-Jordan with partial pivoting.
    for c in 0..k {
        let piv = (c..k).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        for r in 0..k {
            if r != c {
                let f = a[r][c] / a[c][c];
                for q in c..=k {
                    a[r][q] -= f * a[c][q];
                }
            }
        }
    }
    let coef: Vec<f64> = (0..k).map(|i| a[i][k] / a[i][i]).collect();
    let fitted: Vec<f64> = (0..n).map(|i| row(i).iter().zip(&coef).map(|(x, c)| x * c).sum()).collect();
    let my = y.iter().sum::<f64>() / n as f64;
    let rss: f64 = y.iter().zip(&fitted).map(|(a, b)| (a - b).powi(2)).sum();
    let tss: f64 = y.iter().map(|v| (v - my).powi(2)).sum();
    let sd = (rss / (n - k) as f64).sqrt();
    let r = if tss > 0.0 { (1.0 - rss / tss).max(0.0).sqrt() } else { 1.0 };
    Some((coef, sd, r))
}

/// The 2.5 and 97.5 percentiles of a bootstrapped estimate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    pub low: f64,
    pub high: f64,
}

impl Interval {
    pub fn contains(&self, v: f64) -> bool {
        self.low <= v && v <= self.high
    }
}

/// How sure a least-squares Gumbel fit is (docs/science.md section 2): the
/// paths resampled with replacement `resamples` times from `seed`, each
/// resample refitted by `least_squares`, and the 2.5 and 97.5 percentiles
/// of u, b and x_p at each probability.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bootstrap {
    pub resamples: usize,
    pub seed: u64,
    /// Resamples that gave a line (a resample of one repeated ratio gives none).
    pub fitted: usize,
    pub u: Interval,
    pub b: Interval,
    /// (p, interval of x_p), in the order asked.
    pub x_p: Vec<(f64, Interval)>,
    /// Each fitted resample's u and b: what a run takes the interval of
    /// x_p from at any p (`x_p_interval`).
    #[serde(default)]
    pub resampled: Vec<Gumbel>,
}

/// The 95 % interval of x_p from the resampled fits: the 2.5 and 97.5
/// percentiles of their x_p (not x_p at the ends of u's and b's intervals,
/// which are correlated). None without resamples.
pub fn x_p_interval(resampled: &[Gumbel], p: f64) -> Option<Interval> {
    if resampled.is_empty() {
        return None;
    }
    let mut xs: Vec<f64> = resampled.iter().map(|g| g.quantile(p)).collect();
    xs.sort_by(f64::total_cmp);
    Some(Interval { low: quantile(&xs, 0.025), high: quantile(&xs, 0.975) })
}

/// The q-quantile of sorted values, interpolated linearly between order
/// statistics (Hyndman and Fan's type 7, numpy's default).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    match sorted.get(lo + 1) {
        Some(&next) => sorted[lo] + frac * (next - sorted[lo]),
        None => sorted[lo],
    }
}

/// The percentile bootstrap of the least-squares fit of `ratios`, with x_p
/// at `probabilities`; None for fewer than 3 ratios or when no resample
/// gives a line. The same seed gives the same intervals.
///
/// ```
/// use runout::science::calibration::bootstrap;
/// let ratios = [0.05, 0.09, 0.12, 0.14, 0.17, 0.2, 0.26, 0.31, 0.4, 0.52];
/// let a = bootstrap(&ratios, &[0.9], 1000, 7).unwrap();
/// assert_eq!(a, bootstrap(&ratios, &[0.9], 1000, 7).unwrap());
/// assert!(a.u.low < a.u.high && a.x_p[0].1.low < a.x_p[0].1.high);
/// ```
pub fn bootstrap(ratios: &[f64], probabilities: &[f64], resamples: usize, seed: u64) -> Option<Bootstrap> {
    use rand::{RngExt, SeedableRng};
    let n = ratios.len();
    if n < 3 || resamples == 0 {
        return None;
    }
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut resampled = Vec::with_capacity(resamples);
    let mut sample = vec![0.0; n];
    for _ in 0..resamples {
        for x in sample.iter_mut() {
            *x = ratios[rng.random_range(0..n)];
        }
        let Some(fit) = least_squares(&sample).filter(|f| f.u.is_finite() && f.b.is_finite()) else { continue };
        resampled.push(Gumbel { u: fit.u, b: fit.b });
    }
    if resampled.is_empty() {
        return None;
    }
    let interval = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        Interval { low: quantile(&v, 0.025), high: quantile(&v, 0.975) }
    };
    let x_p = probabilities.iter().filter_map(|&p| Some((p, x_p_interval(&resampled, p)?))).collect();
    Some(Bootstrap {
        resamples,
        seed,
        fitted: resampled.len(),
        u: interval(resampled.iter().map(|g| g.u).collect()),
        b: interval(resampled.iter().map(|g| g.b).collect()),
        x_p,
        resampled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ratios placed exactly at the Gumbel quantiles of their plotting
    /// positions lie on the line: the fit gives u and b back, with r = 1.
    /// Ratios drawn from a known Gumbel: the 95 % intervals of u and of
    /// x_0.9 cover the truth at about their nominal rate over repeated
    /// samples (a percentile bootstrap of 100 paths covers somewhat less
    /// than 95 %; far from it would be a wrong interval).
    #[test]
    fn bootstrap_intervals_cover_the_truth_at_their_rate() {
        use rand::{RngExt, SeedableRng};
        let truth = Gumbel { u: 0.14, b: 0.08 };
        let (samples, n) = (300, 100);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(20261215);
        let (mut cover_u, mut cover_x, mut cover_b) = (0, 0, 0);
        for k in 0..samples {
            // Inverse CDF: x = u - b ln(-ln F) with F uniform.
            let ratios: Vec<f64> = (0..n).map(|_| truth.quantile(rng.random_range(1e-12..1.0 - 1e-12))).collect();
            let a = bootstrap(&ratios, &[0.9], 400, k).unwrap();
            cover_u += usize::from(a.u.contains(truth.u));
            cover_b += usize::from(a.b.contains(truth.b));
            cover_x += usize::from(a.x_p[0].1.contains(truth.quantile(0.9)));
        }
        for (what, c) in [("u", cover_u), ("b", cover_b), ("x_0.9", cover_x)] {
            let rate = c as f64 / samples as f64;
            eprintln!("{what}: the 95 % interval covered the truth in {c} of {samples} samples");
            assert!((0.85..=0.99).contains(&rate), "{what} covered the truth in {c} of {samples}");
        }
    }

    /// The quantile interpolates between order statistics.
    #[test]
    fn quantiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 5.0);
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert!((quantile(&v, 0.025) - 1.1).abs() < 1e-12);
        assert!((quantile(&v, 0.975) - 4.9).abs() < 1e-12);
    }

    #[test]
    fn least_squares_recovers_exact_quantiles() {
        let g = Gumbel { u: 0.14, b: 0.08 };
        let n = 25;
        let mut x: Vec<f64> = (1..=n).map(|i| g.quantile(weibull_position(i, n))).collect();
        x.reverse();
        let fit = least_squares(&x).unwrap();
        assert!((fit.u - 0.14).abs() < 1e-12 && (fit.b - 0.08).abs() < 1e-12);
        assert!((fit.r - 1.0).abs() < 1e-12);
        assert_eq!(fit.n, 25);
        assert!((fit.points[0].0 - 1.0 / 26.0).abs() < 1e-15);
    }

    #[test]
    fn maximum_likelihood_satisfies_its_equations() {
        let x = [0.05, 0.11, 0.13, 0.2, 0.22, 0.31, 0.09, 0.18, 0.44, 0.16];
        let g = maximum_likelihood(&x).unwrap();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let sw: f64 = x.iter().map(|v| (-v / g.b).exp()).sum();
        let swx: f64 = x.iter().map(|v| v * (-v / g.b).exp()).sum();
        assert!((g.b - (mean - swx / sw)).abs() < 1e-10);
        assert!((g.u - (-g.b * (sw / n).ln())).abs() < 1e-10);
    }

    #[test]
    fn goodness_of_fit_of_a_perfect_sample_is_small() {
        let g = Gumbel { u: 0.14, b: 0.08 };
        let n = 200;
        let x: Vec<f64> = (0..n).map(|i| g.quantile((i as f64 + 0.5) / n as f64)).collect();
        let gof = goodness_of_fit(&x, &g);
        assert!((gof.ks_d - 0.5 / n as f64).abs() < 1e-9, "{gof:?}");
        assert!(gof.ks_p > 0.99);
        assert!(gof.anderson_darling < 0.01);
        // A badly wrong distribution is told apart.
        let bad = goodness_of_fit(&x, &Gumbel { u: 0.4, b: 0.08 });
        assert!(bad.ks_p < 1e-6 && bad.anderson_darling > 10.0);
    }

    #[test]
    fn multiple_regression_recovers_a_plane() {
        let b: Vec<f64> = (0..30).map(|i| 20.0 + i as f64).collect();
        let z: Vec<f64> = (0..30).map(|i| 1e-4 * ((i * 7) % 11) as f64).collect();
        let y: Vec<f64> = b.iter().zip(&z).map(|(b, z)| 1.05 * b - 3130.0 * z - 2.38).collect();
        let (c, sd, r) = multiple(&[b, z], &y).unwrap();
        assert!((c[0] - 1.05).abs() < 1e-9 && (c[1] + 3130.0).abs() < 1e-6 && (c[2] + 2.38).abs() < 1e-8);
        assert!(sd < 1e-8 && (r - 1.0).abs() < 1e-12);
    }
}
