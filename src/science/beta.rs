//! The beta point: where the slope first declines to the threshold angle
//! (docs/science.md section 1).

use crate::science::profile::Profile;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BetaParams {
    /// Threshold slope angle (degrees), 10 in the paper.
    pub angle_deg: f64,
    /// Shortest unbroken run of candidate points (m), so that a short bench
    /// in the track is not taken for the run-out zone.
    pub min_run_m: f64,
}

/// The paper's threshold slope of the beta point (degrees).
pub const BETA_ANGLE_DEG: f64 = 10.0;
/// The shortest unbroken run below the threshold (m): longer than a bench
/// in a track, shorter than a run-out zone.
pub const BETA_MIN_RUN_M: f64 = 30.0;

impl Default for BetaParams {
    fn default() -> Self {
        BetaParams { angle_deg: BETA_ANGLE_DEG, min_run_m: BETA_MIN_RUN_M }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BetaPoint {
    /// Profile index of the beta point.
    pub index: usize,
    /// Horizontal distance from the top, X_beta (m).
    pub x: f64,
    /// Slope distance from the top (m).
    pub s: f64,
    pub z: f64,
    /// The beta angle: atan((z_top - z_beta) / X_beta), degrees.
    pub beta_deg: f64,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BetaError {
    NeverFlattens {
        angle_deg: f64,
        min_run_m: f64,
    },
    NeverSteep {
        angle_deg: f64,
    },
    /// A given beta point off the drawn path: at or above its top, or
    /// past its end.
    GivenOffPath {
        x_m: f64,
        length_m: f64,
    },
    /// A given beta point above the path's split point.
    GivenAboveSplit {
        x_m: f64,
        split_x_m: f64,
    },
    /// A given beta point on ground steeper than `GIVEN_MAX_SLOPE_DEG`.
    GivenSteep {
        x_m: f64,
        slope_deg: f64,
    },
}

impl std::error::Error for BetaError {}

impl std::fmt::Display for BetaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BetaError::NeverFlattens { angle_deg, min_run_m } => write!(
                f,
                "slope never declines to {angle_deg} degrees for {min_run_m} m: extend the path into the run-out zone"
            ),
            BetaError::NeverSteep { angle_deg } => {
                write!(f, "path is nowhere steeper than {angle_deg} degrees: check that it starts in the starting zone")
            }
            BetaError::GivenOffPath { x_m, length_m } => write!(
                f,
                "the given beta point at x = {x_m:.1} m lies off the path (0 to {length_m:.1} m from the top): move it onto the path"
            ),
            BetaError::GivenAboveSplit { x_m, split_x_m } => write!(
                f,
                "the given beta point at x = {x_m:.1} m lies above the split point at x = {split_x_m:.1} m: move one of them"
            ),
            BetaError::GivenSteep { x_m, slope_deg } => write!(
                f,
                "the given beta point at x = {x_m:.1} m lies on a {slope_deg:.1} degree slope, steeper than {GIVEN_MAX_SLOPE_DEG} degrees: that is the track, not the run-out zone; move it down"
            ),
        }
    }
}

/// Where a path's beta point comes from (docs/science.md section 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BetaSource {
    /// The rule: where the slope first declines to the threshold.
    Rule,
    /// Given by hand: a beta line across the path, or its `beta_x_m`.
    Given,
}

impl BetaSource {
    /// The word paths.csv gives it.
    pub fn name(self) -> &'static str {
        match self {
            BetaSource::Rule => "rule",
            BetaSource::Given => "given",
        }
    }
}

/// A path's beta point, where it comes from, and the rule's point beside
/// it (docs/science.md section 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BetaChoice {
    pub point: BetaPoint,
    pub source: BetaSource,
    /// The rule's point (`point` itself where the rule is the source);
    /// None where the rule finds none.
    pub rule: Option<BetaPoint>,
}

impl BetaChoice {
    /// The given point at `given_x` where there is one, else the rule's.
    pub fn find(
        profile: &Profile,
        params: &BetaParams,
        split_x: Option<f64>,
        given_x: Option<f64>,
    ) -> Result<BetaChoice, BetaError> {
        let rule = find_beta(profile, params, split_x);
        match given_x {
            None => rule.map(|point| BetaChoice { point, source: BetaSource::Rule, rule: Some(point) }),
            Some(x) => {
                Ok(BetaChoice { point: given_beta(profile, x, split_x)?, source: BetaSource::Given, rule: rule.ok() })
            }
        }
    }
}

/// Steepest ground a given beta point may lie on (degrees): steeper ground
/// is the track, where no expert puts the beta point.
pub const GIVEN_MAX_SLOPE_DEG: f64 = 30.0;

/// The beta point given by hand at horizontal distance `x_m` from the top
/// (docs/science.md section 1): snapped to the nearest profile point, its
/// elevation the profile's (the DEM's). It must lie on the drawn path,
/// not above the split point (`split_x`), and not on ground steeper than
/// `GIVEN_MAX_SLOPE_DEG`; tan(beta) is then computed as from the rule's
/// point.
///
/// ```
/// use runout::science::beta::given_beta;
/// use runout::science::profile::Profile;
/// // A 30 degree plane to 1000 m, then flat.
/// let t = 30f64.to_radians().tan();
/// let p = Profile::along_x(|x| 1000.0 - t * x.min(1000.0), 1500.0, 10.0);
/// let b = given_beta(&p, 1203.0, None).unwrap();
/// assert_eq!(b.x, 1200.0);
/// assert!((b.beta_deg - (1000.0 * t / 1200.0).atan().to_degrees()).abs() < 1e-12);
/// ```
pub fn given_beta(profile: &Profile, x_m: f64, split_x: Option<f64>) -> Result<BetaPoint, BetaError> {
    let length_m = profile.x_drawn_end;
    if !(x_m > 0.0 && x_m <= length_m + 1e-9) {
        return Err(BetaError::GivenOffPath { x_m, length_m });
    }
    if let Some(split_x_m) = split_x.filter(|&sx| x_m < sx - 1e-9) {
        return Err(BetaError::GivenAboveSplit { x_m, split_x_m });
    }
    // The nearest profile point on the drawn path, below the top.
    let drawn = profile.x.partition_point(|&x| x <= length_m + 1e-9);
    let after = profile.x[..drawn].partition_point(|&x| x < x_m).clamp(1, drawn - 1);
    let index = if after > 1 && x_m - profile.x[after - 1] <= profile.x[after] - x_m { after - 1 } else { after };
    let slope_deg = profile.slope_deg(index);
    if slope_deg > GIVEN_MAX_SLOPE_DEG {
        return Err(BetaError::GivenSteep { x_m, slope_deg });
    }
    let (x, z) = (profile.x[index], profile.z[index]);
    Ok(BetaPoint { index, x, s: profile.s[index], z, beta_deg: ((profile.z_top() - z) / x).atan().to_degrees() })
}

/// Finds the beta point: the first candidate (slope at or below the
/// threshold) followed by an unbroken run of candidates at least
/// `min_run_m` long, the run measured from its first point to its last
/// (docs/science.md section 1). `split_x`: horizontal distance of the split point
/// from the top; candidates must lie at or below it. Without one, candidates
/// lie below the first point steeper than the threshold.
pub fn find_beta(profile: &Profile, params: &BetaParams, split_x: Option<f64>) -> Result<BetaPoint, BetaError> {
    let n = profile.len();
    let is_candidate = |i: usize| profile.slope_deg(i) <= params.angle_deg;
    let first = match split_x {
        Some(sx) => (1..n).find(|&i| profile.x[i] >= sx).unwrap_or(n),
        None => match (1..n).find(|&i| !is_candidate(i)) {
            Some(steep) => steep + 1,
            None => return Err(BetaError::NeverSteep { angle_deg: params.angle_deg }),
        },
    };
    let mut i = first;
    // The beta point lies on the drawn path, not on an --extend-runout extension.
    while i < n && profile.x[i] <= profile.x_drawn_end + 1e-9 {
        if !is_candidate(i) {
            i += 1;
            continue;
        }
        // The run that follows i: candidates i+1..=k, unbroken, measured
        // from its first point to its last.
        let mut k = i;
        while k + 1 < n && is_candidate(k + 1) && (k == i || profile.x[k] - profile.x[i + 1] < params.min_run_m - 1e-9)
        {
            k += 1;
        }
        let run = if k > i { profile.x[k] - profile.x[i + 1] } else { 0.0 };
        if run >= params.min_run_m - 1e-9 && (k > i || params.min_run_m <= 0.0) {
            let x = profile.x[i];
            let z = profile.z[i];
            return Ok(BetaPoint {
                index: i,
                x,
                s: profile.s[i],
                z,
                beta_deg: ((profile.z_top() - z) / x).atan().to_degrees(),
            });
        }
        i = k + 1;
    }
    Err(BetaError::NeverFlattens { angle_deg: params.angle_deg, min_run_m: params.min_run_m })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(z: impl Fn(f64) -> f64, len: f64, ds: f64) -> Profile {
        Profile::along_x(z, len, ds)
    }

    /// A 30 degree plane for 1000 m meeting a flat run-out: the beta point
    /// is the first point on the flat, and beta is 30 degrees.
    #[test]
    fn plane_meeting_flat() {
        let t = 30f64.to_radians().tan();
        let p = profile(|x| 1000.0 - t * x.min(1000.0), 1500.0, 10.0);
        let b = find_beta(&p, &BetaParams::default(), None).unwrap();
        assert_eq!(b.x, 1010.0);
        assert!((b.beta_deg - (1000.0 * t / 1010.0).atan().to_degrees()).abs() < 1e-9);
    }

    #[test]
    fn short_bench_is_not_the_run_out_zone() {
        // 20 m of flat bench at 400..420 m, then steep again.
        let t = 30f64.to_radians().tan();
        let z = move |x: f64| {
            let steep = |x: f64| t * x;
            let drop = if x <= 400.0 {
                steep(x)
            } else if x <= 420.0 {
                steep(400.0)
            } else {
                steep(x - 20.0)
            };
            let drop = drop.min(steep(980.0));
            2000.0 - drop
        };
        let p = profile(z, 1500.0, 10.0);
        let b = find_beta(&p, &BetaParams::default(), None).unwrap();
        assert_eq!(b.x, 1010.0);
    }

    #[test]
    fn split_point_excludes_points_above_it() {
        let t = 30f64.to_radians().tan();
        // Flat bench of 100 m at 400..500 m would be taken without a split.
        let z = move |x: f64| 2000.0 - t * (x.min(400.0) + (x - 500.0).clamp(0.0, 500.0));
        let p = profile(z, 1500.0, 10.0);
        assert_eq!(find_beta(&p, &BetaParams::default(), None).unwrap().x, 410.0);
        assert_eq!(find_beta(&p, &BetaParams::default(), Some(600.0)).unwrap().x, 1010.0);
    }

    /// A given point snaps to the nearest profile point; its beta angle is
    /// the drop from the top over its distance, whatever the rule finds.
    #[test]
    fn given_point_replaces_the_rule() {
        let t = 30f64.to_radians().tan();
        let p = profile(|x| 1000.0 - t * x.min(1000.0) - 0.05 * (x - 1000.0).max(0.0), 1500.0, 10.0);
        let b = given_beta(&p, 1096.0, None).unwrap();
        assert_eq!((b.index, b.x), (110, 1100.0));
        let z = 1000.0 - t * 1000.0 - 0.05 * 100.0;
        assert!((b.z - z).abs() < 1e-9);
        assert!((b.beta_deg - ((1000.0 - z) / 1100.0).atan().to_degrees()).abs() < 1e-12);
        // Halfway between two points: the upper one.
        assert_eq!(given_beta(&p, 1105.0, None).unwrap().x, 1100.0);
        assert_eq!(given_beta(&p, 1105.1, None).unwrap().x, 1110.0);
    }

    #[test]
    fn given_point_off_the_path_above_the_split_or_on_the_track_is_an_error() {
        let t = 30f64.to_radians().tan();
        let p = profile(|x| 1000.0 - t * x.min(1000.0), 1500.0, 10.0);
        assert_eq!(given_beta(&p, 0.0, None), Err(BetaError::GivenOffPath { x_m: 0.0, length_m: 1500.0 }));
        assert_eq!(given_beta(&p, 1600.0, None), Err(BetaError::GivenOffPath { x_m: 1600.0, length_m: 1500.0 }));
        assert_eq!(
            given_beta(&p, 1100.0, Some(1200.0)),
            Err(BetaError::GivenAboveSplit { x_m: 1100.0, split_x_m: 1200.0 })
        );
        assert!(given_beta(&p, 1200.0, Some(1200.0)).is_ok());
        let steep = profile(|x| 1000.0 - 35f64.to_radians().tan() * x.min(1000.0), 1500.0, 10.0);
        match given_beta(&steep, 500.0, None) {
            Err(BetaError::GivenSteep { x_m, slope_deg }) => {
                assert_eq!(x_m, 500.0);
                assert!((slope_deg - 35.0).abs() < 1e-9, "{slope_deg}");
            }
            other => panic!("{other:?}"),
        }
        // The first point on the flat: the slope into it is the plane's.
        assert!(matches!(given_beta(&steep, 1000.0, None), Err(BetaError::GivenSteep { .. })));
        assert!(given_beta(&steep, 1010.0, None).is_ok());
    }

    #[test]
    fn never_flattens_is_an_error() {
        let p = profile(|x| 1000.0 - 0.5 * x, 1000.0, 10.0);
        assert!(matches!(find_beta(&p, &BetaParams::default(), None), Err(BetaError::NeverFlattens { .. })));
    }
}
