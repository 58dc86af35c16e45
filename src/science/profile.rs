//! Long profile of a path: the centreline resampled at an even horizontal
//! step with elevations from the terrain (docs/science.md section 0).

use geo::Coord;

/// Why an elevation could not be had at a map position.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SampleError {
    /// The position lies outside the terrain model.
    OffTerrain,
    /// A cell needed for interpolation holds nodata.
    NoData,
    /// A cell needed for interpolation holds a value no terrain has
    /// (`plausible_elevation`): an undeclared nodata value or a spike. The
    /// cell's centre in map coordinates.
    Implausible { value: f64, cell: Coord<f64> },
}

/// Elevations that terrain has, in metres (docs/science.md section 1): the Dead
/// Sea shore lies near -430 m and Everest's top near 8 850 m, so a value
/// outside -500 to 9 000 m (an undeclared nodata value such as -9999,
/// -32768 or the float maximum among them) is an artefact.
pub const PLAUSIBLE_Z: std::ops::RangeInclusive<f64> = -500.0..=9000.0;

/// The steepest step between neighbouring profile points that terrain has
/// (docs/science.md section 1): steeper is a spike or a hole in the DEM.
pub const MAX_STEP_DEG: f64 = 80.0;

/// Whether a step of `dz` over `dx` horizontal metres is steeper than
/// terrain (`MAX_STEP_DEG`).
fn impossible_step(dz: f64, dx: f64) -> bool {
    dz.abs() > MAX_STEP_DEG.to_radians().tan() * dx
}

/// Whether `z` is an elevation terrain can have (see `PLAUSIBLE_Z`).
pub fn plausible_elevation(z: f64) -> bool {
    PLAUSIBLE_Z.contains(&z)
}

/// Values that DEMs use for "no data" without always declaring it.
fn common_nodata(v: f64) -> bool {
    [-9999.0, -32768.0, -32767.0, 32767.0, 65535.0, f32::MAX as f64, f32::MIN as f64, f64::MAX, f64::MIN].contains(&v)
}

/// A value as it reads in a message: whole numbers as they are, huge ones
/// in scientific notation.
pub fn value_words(v: f64) -> String {
    if v.abs() >= 1e7 {
        format!("{v:e}")
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

/// Terrain elevation at a map position, in the terrain's CRS (metres).
pub trait Elevation {
    fn elevation(&self, at: Coord<f64>) -> Result<f64, SampleError>;
}

/// Why a profile could not be built.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ProfileError {
    TooShort {
        length_m: f64,
    },
    Sample {
        error: SampleError,
        at: Coord<f64>,
        x_m: f64,
    },
    /// Two neighbouring profile points farther apart in height than
    /// terrain can be (`MAX_STEP_DEG`): from `from` to `to`, `x_m` along the
    /// path where the step ends.
    Step {
        from: Coord<f64>,
        to: Coord<f64>,
        x_m: f64,
        dz: f64,
        dx: f64,
    },
}

impl std::error::Error for ProfileError {}

impl std::fmt::Display for ProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ProfileError::TooShort { length_m } => write!(
                f,
                "path is only {length_m:.1} m long: it needs at least two profile steps; draw it from the starting zone into the run-out zone"
            ),
            ProfileError::Sample { error: SampleError::OffTerrain, at, x_m } => write!(
                f,
                "path leaves the DEM at ({:.1}, {:.1}), {x_m:.0} m along the path: use a DEM that covers the whole path, or check the path's CRS",
                at.x, at.y
            ),
            ProfileError::Sample { error: SampleError::NoData, at, x_m } => write!(
                f,
                "DEM has nodata under the path at ({:.1}, {:.1}), {x_m:.0} m along the path: fill the DEM's holes or redraw the path",
                at.x, at.y
            ),
            ProfileError::Sample { error: SampleError::Implausible { value, cell }, x_m, .. } => {
                let v = value_words(*value);
                let what = if common_nodata(*value) {
                    format!("a common nodata value the DEM does not declare: declare it with `gdal_edit -a_nodata {v} DEM` and fill the hole, or redraw the path around it")
                } else {
                    format!(
                        "no terrain lies outside {:.0} to {:.0} m: an undeclared nodata value or a spike; declare it with `gdal_edit -a_nodata {v} DEM`, or fill the cell",
                        PLAUSIBLE_Z.start(),
                        PLAUSIBLE_Z.end()
                    )
                };
                write!(
                    f,
                    "the DEM cell at ({:.1}, {:.1}) under the path, {x_m:.0} m along it, holds {v}, which is no elevation ({what})",
                    cell.x, cell.y
                )
            }
            ProfileError::Step { from, to, x_m, dz, dx } => write!(
                f,
                "the DEM {} {:.0} m over one {dx:.1} m step ({:.1} degrees) from ({:.1}, {:.1}) to ({:.1}, {:.1}), {x_m:.0} m along the path: \
                 no terrain is steeper than {MAX_STEP_DEG:.0} degrees there, so it is a spike or a hole in the DEM; fill or mask those cells",
                if *dz > 0.0 { "rises" } else { "falls" },
                dz.abs(),
                (dz.abs() / dx).atan().to_degrees(),
                from.x,
                from.y,
                to.x,
                to.y
            ),
        }
    }
}

/// Map positions at horizontal distances 0, ds, 2 ds, ... along a polyline,
/// and its last vertex (a shorter final step) when the length is not a
/// multiple of `ds`. Returns (x, position) pairs.
pub fn stations(line: &[Coord<f64>], ds: f64) -> Vec<(f64, Coord<f64>)> {
    assert!(ds > 0.0, "profile step must be positive");
    let mut out = Vec::new();
    if line.is_empty() {
        return out;
    }
    let mut seg_start_x = 0.0;
    let mut next = 0.0;
    for pair in line.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let len = (b - a).x.hypot((b - a).y);
        if len == 0.0 {
            continue;
        }
        while next <= seg_start_x + len + 1e-9 {
            let t = ((next - seg_start_x) / len).clamp(0.0, 1.0);
            out.push((next, a + (b - a) * t));
            next += ds;
        }
        seg_start_x += len;
    }
    let last = *line.last().unwrap();
    let end_gap = seg_start_x - out.last().map_or(-1.0, |s| s.0);
    // A final step shorter than 1 % of ds is dropped rather than kept as a
    // near-zero step whose slope would be meaningless.
    if out.is_empty() || end_gap > 0.01 * ds {
        out.push((seg_start_x, last));
    }
    out
}

/// The stations of a straight extension of a polyline beyond its last
/// vertex, `extend_m` long, in the direction of its last segment: at the
/// same multiples of `ds` from the first vertex as `stations`, and at the
/// extension's end. Returns (x, position) pairs.
pub fn extension_stations(line: &[Coord<f64>], ds: f64, extend_m: f64) -> Vec<(f64, Coord<f64>)> {
    let (Some(&end), Some(dir)) = (line.last(), end_direction(line)) else { return Vec::new() };
    let len = length(line);
    let mut out = Vec::new();
    let mut k = (len / ds).floor() + 1.0;
    loop {
        let xk = (k * ds).min(len + extend_m);
        if xk - len >= 0.01 * ds {
            out.push((xk, end + dir * (xk - len)));
        }
        if xk >= len + extend_m {
            return out;
        }
        k += 1.0;
    }
}

/// Unit vector of a polyline's last segment of non-zero length.
fn end_direction(line: &[Coord<f64>]) -> Option<Coord<f64>> {
    line.windows(2).rev().find_map(|w| {
        let d = w[1] - w[0];
        let n = d.x.hypot(d.y);
        (n > 0.0).then(|| d / n)
    })
}

/// Horizontal length of a polyline.
pub fn length(line: &[Coord<f64>]) -> f64 {
    line.windows(2).map(|p| (p[1] - p[0]).x.hypot((p[1] - p[0]).y)).sum()
}

/// A long profile: parallel arrays, index 0 at the top.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    /// Horizontal distance from the top (m).
    pub x: Vec<f64>,
    /// Elevation (m).
    pub z: Vec<f64>,
    /// Slope (along-ground) distance from the top (m).
    pub s: Vec<f64>,
    /// Map position in the terrain's CRS.
    pub map: Vec<Coord<f64>>,
    /// Horizontal distance of the drawn path's end; beyond it the profile is
    /// the straight extension of `--extend-runout`.
    pub x_drawn_end: f64,
    /// The horizontal step it was sampled at (m): the run's, fixed once.
    pub ds: f64,
}

impl Profile {
    /// Samples the terrain at the stations of `line` (already oriented
    /// downhill) every `ds` metres.
    pub fn extract(line: &[Coord<f64>], ds: f64, terrain: &impl Elevation) -> Result<Profile, ProfileError> {
        let st = stations(line, ds);
        if st.len() < 3 {
            return Err(ProfileError::TooShort { length_m: length(line) });
        }
        let mut z = Vec::with_capacity(st.len());
        for &(x_m, at) in &st {
            z.push(terrain.elevation(at).map_err(|error| ProfileError::Sample { error, at, x_m })?);
        }
        let x: Vec<f64> = st.iter().map(|s| s.0).collect();
        let map = st.iter().map(|s| s.1).collect();
        let p = Profile::from_parts(x, z, map, ds);
        match p.first_impossible_step() {
            Some(i) => Err(p.step_error(i)),
            None => Ok(p),
        }
    }

    /// The first point i whose step from point i - 1 is steeper than
    /// terrain (`MAX_STEP_DEG`), if any.
    pub fn first_impossible_step(&self) -> Option<usize> {
        (1..self.len()).find(|&i| impossible_step(self.z[i] - self.z[i - 1], self.x[i] - self.x[i - 1]))
    }

    fn step_error(&self, i: usize) -> ProfileError {
        ProfileError::Step {
            from: self.map[i - 1],
            to: self.map[i],
            x_m: self.x[i],
            dz: self.z[i] - self.z[i - 1],
            dx: self.x[i] - self.x[i - 1],
        }
    }

    /// As `extract`, and the path continued straight beyond its last vertex
    /// (in the direction of its last segment) by up to `extend_m` metres,
    /// at the same step: as far as the terrain has elevations there.
    pub fn extract_extended(
        line: &[Coord<f64>],
        ds: f64,
        terrain: &impl Elevation,
        extend_m: f64,
    ) -> Result<Profile, ProfileError> {
        let mut p = Profile::extract(line, ds, terrain)?;
        let drawn_end = p.x_end();
        let (mut x, mut z, mut map) = (p.x.clone(), p.z.clone(), p.map.clone());
        // As far as the terrain has elevations, and believable ones: the
        // extension stops before nodata, an artefact or an impossible step.
        for (xk, at) in extension_stations(line, ds, extend_m) {
            let Ok(zk) = terrain.elevation(at) else { break };
            let (xl, zl) = (*x.last().unwrap(), *z.last().unwrap());
            if impossible_step(zk - zl, xk - xl) {
                break;
            }
            x.push(xk);
            z.push(zk);
            map.push(at);
        }
        p = Profile::from_parts(x, z, map, ds);
        p.x_drawn_end = drawn_end;
        Ok(p)
    }

    /// Builds a profile from horizontal distances, elevations and positions
    /// sampled every `ds` metres; slope distance follows from them.
    pub fn from_parts(x: Vec<f64>, z: Vec<f64>, map: Vec<Coord<f64>>, ds: f64) -> Profile {
        assert!(x.len() == z.len() && x.len() == map.len());
        let mut s = Vec::with_capacity(x.len());
        let mut acc = 0.0;
        for i in 0..x.len() {
            if i > 0 {
                acc += (x[i] - x[i - 1]).hypot(z[i] - z[i - 1]);
            }
            s.push(acc);
        }
        let x_drawn_end = x.last().copied().unwrap_or(0.0);
        Profile { x, z, s, map, x_drawn_end, ds }
    }

    /// A straight profile along the map's x axis with elevations `z(x)`
    /// every `ds` metres: analytic paths for tests and calibration checks.
    pub fn along_x(z: impl Fn(f64) -> f64, len: f64, ds: f64) -> Profile {
        let n = (len / ds).round() as usize + 1;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * ds).collect();
        let zs = x.iter().map(|&x| z(x)).collect();
        let map = x.iter().map(|&x| Coord { x, y: 0.0 }).collect();
        Profile::from_parts(x, zs, map, ds)
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn x_end(&self) -> f64 {
        *self.x.last().unwrap()
    }

    pub fn z_top(&self) -> f64 {
        self.z[0]
    }

    /// Local slope at point i (degrees), downhill positive:
    /// `atan((z[i-1] - z[i]) / dx)` (docs/science.md section 1); NaN at the top.
    pub fn slope_deg(&self, i: usize) -> f64 {
        if i == 0 {
            return f64::NAN;
        }
        ((self.z[i - 1] - self.z[i]) / (self.x[i] - self.x[i - 1])).atan().to_degrees()
    }

    /// Index of the segment [i, i+1] that holds horizontal distance `x`,
    /// with the fraction t along it. None outside the profile.
    fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let end = self.x_end();
        if !(0.0..=end + 1e-9).contains(&x) {
            return None;
        }
        let i = match self.x.binary_search_by(|v| v.total_cmp(&x)) {
            Ok(i) => i.min(self.len() - 2),
            Err(i) => i.saturating_sub(1).min(self.len() - 2),
        };
        let t = ((x - self.x[i]) / (self.x[i + 1] - self.x[i])).clamp(0.0, 1.0);
        Some((i, t))
    }

    /// Elevation at horizontal distance `x`, linear between profile points.
    pub fn z_at(&self, x: f64) -> Option<f64> {
        self.locate(x).map(|(i, t)| self.z[i] + t * (self.z[i + 1] - self.z[i]))
    }

    /// Slope distance at horizontal distance `x`.
    pub fn s_at(&self, x: f64) -> Option<f64> {
        self.locate(x).map(|(i, t)| self.s[i] + t * (self.s[i + 1] - self.s[i]))
    }

    /// Map position at horizontal distance `x`.
    pub fn map_at(&self, x: f64) -> Option<Coord<f64>> {
        self.locate(x).map(|(i, t)| self.map[i] + (self.map[i + 1] - self.map[i]) * t)
    }

    /// Horizontal distance at slope distance `s`, linear between points.
    pub fn x_at_s(&self, s: f64) -> Option<f64> {
        if !(0.0..=self.s.last().unwrap() + 1e-9).contains(&s) {
            return None;
        }
        let i = match self.s.binary_search_by(|v| v.total_cmp(&s)) {
            Ok(i) => i.min(self.len() - 2),
            Err(i) => i.saturating_sub(1).min(self.len() - 2),
        };
        let t = ((s - self.s[i]) / (self.s[i + 1] - self.s[i])).clamp(0.0, 1.0);
        Some(self.x[i] + t * (self.x[i + 1] - self.x[i]))
    }

    /// Unit vector of the path's map direction at `x` (downhill).
    pub fn direction_at(&self, x: f64) -> Option<Coord<f64>> {
        let (i, _) = self.locate(x)?;
        let d = self.map[i + 1] - self.map[i];
        let n = d.x.hypot(d.y);
        (n > 0.0).then(|| d / n)
    }
}

/// The part of a polyline between horizontal distances `x0` and `x1` from
/// its first vertex, with its own vertices between them; None outside it.
pub fn sub_line(line: &[Coord<f64>], x0: f64, x1: f64) -> Option<Vec<Coord<f64>>> {
    let total = length(line);
    if !(x0 >= -1e-9 && x1 <= total + 1e-6 && x0 <= x1) {
        return None;
    }
    let mut out = Vec::new();
    let mut start = 0.0;
    for pair in line.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let len = (b - a).x.hypot((b - a).y);
        let end = start + len;
        let at = |x: f64| if len > 0.0 { a + (b - a) * ((x - start) / len).clamp(0.0, 1.0) } else { a };
        if out.is_empty() && x0 <= end {
            out.push(at(x0));
        }
        if !out.is_empty() {
            if x1 <= end {
                out.push(at(x1));
                return Some(out);
            }
            out.push(b);
        }
        start = end;
    }
    out.push(*line.last()?);
    Some(out)
}

/// Where along a polyline (horizontal distance from its first vertex) lies
/// the point nearest to `p`, and how far `p` is from it.
pub fn project_onto(line: &[Coord<f64>], p: Coord<f64>) -> (f64, f64) {
    let mut best = (0.0, f64::INFINITY);
    let mut start = 0.0;
    for pair in line.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let d = b - a;
        let len2 = d.x * d.x + d.y * d.y;
        let t = if len2 > 0.0 { (((p - a).x * d.x + (p - a).y * d.y) / len2).clamp(0.0, 1.0) } else { 0.0 };
        let q = a + d * t;
        let dist = (p - q).x.hypot((p - q).y);
        if dist < best.1 {
            best = (start + t * len2.sqrt(), dist);
        }
        start += len2.sqrt();
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Plane;
    impl Elevation for Plane {
        fn elevation(&self, at: Coord<f64>) -> Result<f64, SampleError> {
            Ok(1000.0 - at.x)
        }
    }

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn stations_are_evenly_spaced_along_a_bent_line() {
        let line = [c(0.0, 0.0), c(25.0, 0.0), c(25.0, 20.0)];
        let st = stations(&line, 10.0);
        let xs: Vec<f64> = st.iter().map(|s| s.0).collect();
        assert_eq!(xs, vec![0.0, 10.0, 20.0, 30.0, 40.0, 45.0]);
        assert_eq!(st[3].1, c(25.0, 5.0));
        assert_eq!(st[5].1, c(25.0, 20.0));
    }

    #[test]
    fn slope_distance_on_a_45_degree_plane() {
        let line = [c(0.0, 0.0), c(100.0, 0.0)];
        let p = Profile::extract(&line, 10.0, &Plane).unwrap();
        assert_eq!(p.len(), 11);
        assert!((p.s[10] - 100.0 * 2f64.sqrt()).abs() < 1e-9);
        assert!((p.slope_deg(5) - 45.0).abs() < 1e-9);
        assert!((p.z_at(55.0).unwrap() - 945.0).abs() < 1e-9);
        assert_eq!(p.map_at(55.0).unwrap(), c(55.0, 0.0));
        assert!(p.z_at(101.0).is_none());
    }

    #[test]
    fn sub_line_keeps_the_vertices_between() {
        let line = [c(0.0, 0.0), c(100.0, 0.0), c(100.0, 100.0)];
        assert_eq!(sub_line(&line, 50.0, 150.0).unwrap(), vec![c(50.0, 0.0), c(100.0, 0.0), c(100.0, 50.0)]);
        assert_eq!(sub_line(&line, 10.0, 20.0).unwrap(), vec![c(10.0, 0.0), c(20.0, 0.0)]);
        assert_eq!(sub_line(&line, 0.0, 200.0).unwrap(), line.to_vec());
        assert!(sub_line(&line, 0.0, 250.0).is_none());
    }

    #[test]
    fn projection_onto_a_line() {
        let line = [c(0.0, 0.0), c(100.0, 0.0), c(100.0, 100.0)];
        let (x, d) = project_onto(&line, c(105.0, 40.0));
        assert!((x - 140.0).abs() < 1e-9 && (d - 5.0).abs() < 1e-9);
    }
}
