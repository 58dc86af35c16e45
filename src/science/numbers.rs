//! Numbers in words: how a name or a message shows a number.

/// A number as a message shows it: as given where it is short, in
/// scientific notation where it would run to hundreds of digits.
///
/// ```
/// use runout::science::numbers::shown;
/// assert_eq!(shown(0.25), "0.25");
/// assert_eq!(shown(1e308), "1e308");
/// assert_eq!(shown(1e-300), "1e-300");
/// ```
pub fn shown(v: f64) -> String {
    let plain = v.to_string();
    if plain.len() > 12 && v.is_finite() && v != 0.0 && (v.abs() >= 1e9 || v.abs() < 1e-6) {
        format!("{v:e}")
    } else {
        plain
    }
}

/// A count with its noun, singular or plural as the count asks.
///
/// ```
/// use runout::science::numbers::count;
/// assert_eq!(count(1, "path"), "1 path");
/// assert_eq!(count(0, "scenario"), "0 scenarios");
/// assert_eq!(count(12, "scenario"), "12 scenarios");
/// ```
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}
