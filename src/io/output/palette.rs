//! The colour of each scenario, the one table the map's styles, the plots,
//! the report and the atlas table all read: one colour per scenario
//! everywhere.
//!
//! Scenarios are ordered (a higher p, or fewer SD, reaches farther), so the
//! colours run from light teal for the shortest run-out to near black for
//! the longest, each a hue of its own so that neighbours are told apart on
//! the terrain and on the hazard zones' yellow, blue and red.

/// Teal to near black, by rank.
const SCENARIO_RAMP: [(u8, u8, u8); 6] =
    [(0, 170, 130), (0, 130, 190), (70, 80, 200), (130, 50, 170), (90, 0, 110), (30, 0, 50)];

/// Colour k of `count` spread over a ramp (its darkest for a single one).
pub fn spread(ramp: &[(u8, u8, u8)], k: usize, count: usize) -> (u8, u8, u8) {
    if count <= 1 {
        return ramp[ramp.len() - 1];
    }
    ramp[(k * (ramp.len() - 1) + (count - 1) / 2) / (count - 1)]
}

/// The colour of the scenario of rank `rank` (1 for the shortest run-out)
/// among `count`.
///
/// ```
/// use runout::io::output::palette::scenario_rgb;
/// assert_eq!(scenario_rgb(1, 1), (30, 0, 50));
/// assert_eq!(scenario_rgb(1, 2), (0, 170, 130));
/// assert_eq!(scenario_rgb(2, 2), (30, 0, 50));
/// ```
pub fn scenario_rgb(rank: usize, count: usize) -> (u8, u8, u8) {
    spread(&SCENARIO_RAMP, rank.saturating_sub(1), count)
}

/// As `scenario_rgb`, as `#rrggbb`.
pub fn scenario_hex(rank: usize, count: usize) -> String {
    let (r, g, b) = scenario_rgb(rank, count);
    format!("#{r:02x}{g:02x}{b:02x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_scenarios_have_different_colours_for_up_to_six() {
        for n in 2..=6 {
            let c: Vec<_> = (1..=n).map(|r| scenario_rgb(r, n)).collect();
            assert!(c.windows(2).all(|w| w[0] != w[1]), "{n}: {c:?}");
            assert_eq!(c[n - 1], (30, 0, 50), "the longest is the darkest");
        }
    }
}
