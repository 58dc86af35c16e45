//! Zones for mapping (docs/science.md section 5): the stretches of a path in which
//! the design speed, or the impact pressure `P = rho u^2`, lies in one class.

use crate::science::speed::{reach_length, segment_u2, Run, Track};

/// The speed classes' breaks a map shows unless told (m/s).
pub const SPEED_BREAKS_MS: [f64; 5] = [5.0, 10.0, 20.0, 30.0, 40.0];
/// The pressure classes' breaks (kPa): the Swiss hazard zones' 3 and 30.
pub const PRESSURE_BREAKS_KPA: [f64; 2] = [3.0, 30.0];
/// The flowing snow's density for P = rho u^2 (kg/m3).
pub const SNOW_DENSITY_KG_M3: f64 = 300.0;

/// Class breaks of a quantity that is a function of u^2, expressed as the
/// u^2 at each break (ascending).
#[derive(Debug, Clone, PartialEq)]
pub struct Classes {
    /// Breaks in the quantity's own unit (m/s or kPa), ascending.
    pub breaks: Vec<f64>,
    /// The same breaks as u^2 (m^2/s^2).
    pub u2_breaks: Vec<f64>,
}

impl Classes {
    /// Speed classes from breaks in m/s.
    pub fn speed(breaks: &[f64]) -> Classes {
        Classes { breaks: breaks.to_vec(), u2_breaks: breaks.iter().map(|b| b * b).collect() }
    }

    /// Pressure classes from breaks in kPa, with P = rho u^2.
    pub fn pressure(breaks_kpa: &[f64], rho: f64) -> Classes {
        Classes { breaks: breaks_kpa.to_vec(), u2_breaks: breaks_kpa.iter().map(|&p| u2_at_kpa(rho, p)).collect() }
    }

    pub fn count(&self) -> usize {
        self.breaks.len() + 1
    }

    /// Class of a u^2 value: how many breaks lie at or below it.
    pub fn of(&self, u2: f64) -> usize {
        self.u2_breaks.iter().take_while(|&&b| b <= u2).count()
    }

    /// Lower and upper bound of class k in the quantity's unit; the top class
    /// has no upper bound.
    pub fn bounds(&self, k: usize) -> (f64, Option<f64>) {
        let lo = if k == 0 { 0.0 } else { self.breaks[k - 1] };
        (lo, self.breaks.get(k).copied())
    }

    /// "5-10", or "40+" for the top class.
    pub fn label(&self, k: usize, unit: &str) -> String {
        match self.bounds(k) {
            (lo, Some(hi)) => format!("{lo}-{hi} {unit}"),
            (lo, None) => format!("{lo}+ {unit}"),
        }
    }
}

/// Impact pressure `P = rho u^2` in kPa, of a flow of density `rho`
/// (kg/m^3) at speed squared `u2` (m^2/s^2) (docs/science.md section 5).
///
/// ```
/// // 300 kg/m3 at 10 m/s: 30 kPa, the Swiss red zone's lower bound.
/// assert_eq!(runout::science::zones::pressure_kpa(300.0, 100.0), 30.0);
/// ```
pub fn pressure_kpa(rho: f64, u2: f64) -> f64 {
    rho * u2 / 1000.0
}

/// The speed squared at which a flow of density `rho` presses `p_kpa`.
pub fn u2_at_kpa(rho: f64, p_kpa: f64) -> f64 {
    p_kpa * 1000.0 / rho
}

/// One stretch of a path in one class, by slope distance from the top.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stretch {
    pub class: usize,
    pub s_from: f64,
    pub s_to: f64,
    /// Largest u^2 on the stretch.
    pub u2_max: f64,
}

/// Splits the run from the top to its stop into stretches of one class.
/// Within a segment u^2 is monotone, so each break is crossed at most once
/// and the crossing is found from the exact segment solution.
pub fn stretches(run: &Run, track: &Track, classes: &Classes) -> Vec<Stretch> {
    stretches_from(run, track, &run.gammas(track), classes, 0.0)
}

/// As `stretches`, for a run released `s_release` metres (slope distance)
/// below the top: distances are from the top, and the stretch above the
/// release point, where the mass is at rest, is in the lowest class.
/// `gammas` are the run's segments' (`Run::gammas`).
pub fn stretches_from(run: &Run, track: &Track, gammas: &[f64], classes: &Classes, s_release: f64) -> Vec<Stretch> {
    let mut out: Vec<Stretch> = Vec::new();
    let mut push = |class: usize, s_from: f64, s_to: f64, u2_max: f64| {
        if s_to <= s_from {
            return;
        }
        match out.last_mut() {
            Some(last) if last.class == class => {
                last.s_to = s_to;
                last.u2_max = last.u2_max.max(u2_max);
            }
            _ => out.push(Stretch { class, s_from, s_to, u2_max }),
        }
    };
    push(0, -s_release, 0.0, 0.0);
    for (s_top, len, gamma, u2_top) in run.segments(track, gammas) {
        let u2_foot = segment_u2(u2_top, gamma, run.d0, len).max(0.0);
        let (lo, hi) = (u2_top.min(u2_foot), u2_top.max(u2_foot));
        let mut cuts: Vec<f64> = classes
            .u2_breaks
            .iter()
            .filter(|&&b| b > lo && b < hi)
            .filter_map(|&b| reach_length(u2_top, gamma, run.d0, len, b))
            .collect();
        cuts.sort_by(f64::total_cmp);
        let mut a = 0.0;
        for l in cuts.into_iter().chain(std::iter::once(len)) {
            let (ua, ub) =
                (segment_u2(u2_top, gamma, run.d0, a).max(0.0), segment_u2(u2_top, gamma, run.d0, l).max(0.0));
            let mid = segment_u2(u2_top, gamma, run.d0, 0.5 * (a + l)).max(0.0);
            push(classes.of(mid), s_top + a, s_top + l, ua.max(ub));
            a = l;
        }
    }
    for st in &mut out {
        st.s_from += s_release;
        st.s_to += s_release;
    }
    // The first stretch starts exactly at the top.
    if let Some(first) = out.first_mut() {
        first.s_from = 0.0;
    }
    out
}

/// One stretch of an envelope, and which scenario reaches its highest value.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnvelopeStretch {
    pub stretch: Stretch,
    /// Index (into the scenarios given) of the scenario whose u^2 is the
    /// highest on the stretch.
    pub governing: usize,
}

/// The envelope of several scenarios' zones (docs/science.md section 5): at every
/// point from the top to the farthest stop, the highest class that any
/// scenario reaching that point is in there. `zones[k]` are scenario k's
/// stretches (from the top, tiling its run); `u2_max(k, a, b)` is its
/// highest u^2 between slope distances a and b. The stretches returned tile
/// the path once; adjacent ones differ in class.
///
/// ```
/// use runout::science::zones::{envelope, Stretch};
/// let st = |class, s_from, s_to, u2_max| Stretch { class, s_from, s_to, u2_max };
/// // A short run in class 1 to 100 m; a long one in class 0 to 60 m, then 2.
/// let short = [st(1, 0.0, 100.0, 50.0)];
/// let long = [st(0, 0.0, 60.0, 20.0), st(2, 60.0, 300.0, 900.0)];
/// let e = envelope(&[&short[..], &long[..]], |k, _, _| [50.0, 900.0][k]);
/// let classes: Vec<(usize, f64, f64, usize)> =
///     e.iter().map(|e| (e.stretch.class, e.stretch.s_from, e.stretch.s_to, e.governing)).collect();
/// assert_eq!(classes, vec![(1, 0.0, 60.0, 0), (2, 60.0, 300.0, 1)]);
/// ```
pub fn envelope(zones: &[&[Stretch]], u2_max: impl Fn(usize, f64, f64) -> f64) -> Vec<EnvelopeStretch> {
    let mut cuts: Vec<f64> = zones.iter().flat_map(|z| z.iter().flat_map(|s| [s.s_from, s.s_to])).collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut out: Vec<EnvelopeStretch> = Vec::new();
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mid = 0.5 * (a + b);
        // (class, u2 max, scenario) of every scenario that runs over [a, b].
        let best = zones
            .iter()
            .enumerate()
            .filter_map(|(k, z)| z.iter().find(|s| s.s_from <= mid && mid < s.s_to).map(|s| (s.class, k)))
            .map(|(class, k)| (class, u2_max(k, a, b), k))
            .max_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)).then(y.2.cmp(&x.2)));
        let Some((class, u2, k)) = best else { continue };
        match out.last_mut() {
            Some(last) if last.stretch.class == class && last.stretch.s_to == a => {
                last.stretch.s_to = b;
                if u2 > last.stretch.u2_max {
                    last.stretch.u2_max = u2;
                    last.governing = k;
                }
            }
            _ => out.push(EnvelopeStretch { stretch: Stretch { class, s_from: a, s_to: b, u2_max: u2 }, governing: k }),
        }
    }
    out
}
