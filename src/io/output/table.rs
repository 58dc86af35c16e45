//! A table of records with optional geometry: the one shape that the CSV,
//! GeoJSON and GeoPackage writers all take, so that a layer's columns are
//! defined once.

use crate::io::output::layer::Layer;
use geo::Coord;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Text,
    /// Text the user gave (a path's id or name): in CSV, a cell that a
    /// spreadsheet would take for a formula (it begins with `=`, `+`, `-`,
    /// `@`, a tab or a carriage return) is written behind a `'`.
    UserText,
    /// A whole number; where the row has none it is written empty.
    Int,
    Bool,
    /// A real number written with this many decimals.
    Real(usize),
    /// A date and time, as text (ISO 8601); in a GeoPackage a DATETIME that
    /// defaults to the time of writing where a row gives none.
    Timestamp,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    pub name: &'static str,
    pub kind: Kind,
    /// The runs it has values in.
    pub applies: Applies,
}

/// The runs a column has values in: in the others every row of it is
/// empty, and GeoJSON leaves it out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Applies {
    Always,
    /// Runs of a Gumbel range (a scenario's `p`).
    GumbelRuns,
    /// Runs of an alpha-beta regression (a scenario's `sd`).
    RegressionRuns,
    /// Runs with split points (`x_split_m`).
    WithSplitPoints,
    /// Runs whose range carries the bootstrap's fits (the run-out band's
    /// columns).
    WithBand,
}

/// What a run has that some columns apply to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunColumns {
    /// The model is an alpha-beta regression, not a Gumbel range.
    pub regression: bool,
    pub split_points: bool,
    /// Some range carries the bootstrap's fits: run-outs have a band.
    pub band: bool,
}

impl Applies {
    /// Does a column of this kind have values in such a run?
    pub fn to(self, run: RunColumns) -> bool {
        match self {
            Applies::Always => true,
            Applies::GumbelRuns => !run.regression,
            Applies::RegressionRuns => run.regression,
            Applies::WithSplitPoints => run.split_points,
            Applies::WithBand => run.band,
        }
    }
}

impl Field {
    /// This field, with values only in the runs `applies` names.
    pub const fn only(self, applies: Applies) -> Field {
        Field { applies, ..self }
    }
}

pub const fn text(name: &'static str) -> Field {
    Field { name, kind: Kind::Text, applies: Applies::Always }
}
pub const fn user_text(name: &'static str) -> Field {
    Field { name, kind: Kind::UserText, applies: Applies::Always }
}
pub const fn int(name: &'static str) -> Field {
    Field { name, kind: Kind::Int, applies: Applies::Always }
}
pub const fn boolean(name: &'static str) -> Field {
    Field { name, kind: Kind::Bool, applies: Applies::Always }
}
pub const fn timestamp(name: &'static str) -> Field {
    Field { name, kind: Kind::Timestamp, applies: Applies::Always }
}
pub const fn real(name: &'static str, decimals: usize) -> Field {
    Field { name, kind: Kind::Real(decimals), applies: Applies::Always }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Text(String),
    Int(i64),
    Bool(bool),
    /// None (or a non-finite number) is written as empty / null.
    Real(Option<f64>),
}

impl From<&str> for Value {
    fn from(s: &str) -> Value {
        Value::Text(s.to_string())
    }
}
impl From<String> for Value {
    fn from(s: String) -> Value {
        Value::Text(s)
    }
}
impl From<f64> for Value {
    fn from(v: f64) -> Value {
        Value::Real(Some(v))
    }
}
impl From<Option<f64>> for Value {
    fn from(v: Option<f64>) -> Value {
        Value::Real(v)
    }
}
impl From<Option<usize>> for Value {
    fn from(v: Option<usize>) -> Value {
        v.map_or(Value::Real(None), |v| Value::Int(v as i64))
    }
}
impl From<usize> for Value {
    fn from(v: usize) -> Value {
        Value::Int(v as i64)
    }
}
impl From<bool> for Value {
    fn from(v: bool) -> Value {
        Value::Bool(v)
    }
}

/// Geometry in the DEM's CRS.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Point(Coord<f64>),
    Line(Vec<Coord<f64>>),
    /// Polygons, each a list of closed rings (outer ring first).
    MultiPolygon(Vec<Vec<Vec<Coord<f64>>>>),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeKind {
    Point,
    Line,
    MultiPolygon,
}

/// An output column bound to the function that fills it from a row `R`.
pub struct Column<R> {
    pub name: &'static str,
    pub kind: Kind,
    pub get: fn(&R) -> Value,
    /// The runs it has values in.
    pub applies: Applies,
}

impl<R> Column<R> {
    pub fn field(&self) -> Field {
        Field { name: self.name, kind: self.kind, applies: self.applies }
    }
}

pub fn col<R>(name: &'static str, kind: Kind, get: fn(&R) -> Value) -> Column<R> {
    Column { name, kind, get, applies: Applies::Always }
}

/// A column with values only in the runs `applies` names.
pub fn col_in<R>(name: &'static str, kind: Kind, applies: Applies, get: fn(&R) -> Value) -> Column<R> {
    Column { name, kind, get, applies }
}

/// The values of one row, in column order.
pub fn values<R>(columns: &[Column<R>], row: &R) -> Vec<Value> {
    columns.iter().map(|c| (c.get)(row)).collect()
}

/// As `values`, into `out` (its allocation reused, row after row).
pub fn values_into<R>(columns: &[Column<R>], row: &R, out: &mut Vec<Value>) {
    out.clear();
    out.extend(columns.iter().map(|c| (c.get)(row)));
}

pub fn fields<R>(columns: &[Column<R>]) -> Vec<Field> {
    columns.iter().map(Column::field).collect()
}

#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The table's name in a GeoPackage, and its file's name beside it.
    pub name: &'static str,
    /// The map layer it is, where it is one (its name is then the layer's).
    pub layer: Option<Layer>,
    pub fields: Vec<Field>,
    /// The geometry type of the layer, when it has one.
    pub shape: Option<ShapeKind>,
    pub rows: Vec<(Vec<Value>, Option<Shape>)>,
}

impl Table {
    pub fn new(name: &'static str, fields: &[Field], shape: Option<ShapeKind>) -> Table {
        Table { name, layer: None, fields: fields.to_vec(), shape, rows: Vec::new() }
    }

    /// A table of these columns.
    pub fn of<R>(name: &'static str, columns: &[Column<R>], shape: Option<ShapeKind>) -> Table {
        Table { name, layer: None, fields: fields(columns), shape, rows: Vec::new() }
    }

    /// The map layer `layer`, of these fields.
    pub fn for_layer(layer: Layer, fields: &[Field], shape: Option<ShapeKind>) -> Table {
        Table { layer: Some(layer), ..Table::new(layer.name(), fields, shape) }
    }

    /// The map layer `layer`, of these columns.
    pub fn layer_of<R>(layer: Layer, columns: &[Column<R>], shape: Option<ShapeKind>) -> Table {
        Table { layer: Some(layer), ..Table::of(layer.name(), columns, shape) }
    }

    /// The value of column `name` in row `row`; None where there is no
    /// such column.
    pub fn get(&self, row: usize, name: &str) -> Option<&Value> {
        let i = self.fields.iter().position(|f| f.name == name)?;
        self.rows.get(row).map(|(v, _)| &v[i])
    }

    /// As `get`, as the CSV writes it.
    pub fn text(&self, row: usize, name: &str) -> String {
        let i = self.fields.iter().position(|f| f.name == name);
        i.and_then(|i| self.rows.get(row).map(|(v, _)| cell(&v[i], self.fields[i].kind))).unwrap_or_default()
    }

    pub fn push(&mut self, values: Vec<Value>, shape: Option<Shape>) {
        assert_eq!(values.len(), self.fields.len(), "row of {} has the wrong number of values", self.name);
        self.rows.push((values, shape));
    }
}

/// A value as the CSV writes it: reals with their field's decimals.
pub fn cell(v: &Value, kind: Kind) -> String {
    let mut s = String::new();
    push_cell(&mut s, v, kind);
    s
}

/// Would a spreadsheet opening a CSV take this cell for a formula?
pub fn formula_like(s: &str) -> bool {
    s.starts_with(['=', '+', '-', '@', '\t', '\r'])
}

/// `cell`, appended to `out` (no allocation of its own: a CSV row is
/// written through one buffer).
pub fn push_cell(out: &mut String, v: &Value, kind: Kind) {
    match v {
        Value::Text(s) => out.push_str(s),
        // SAFETY: a number's text is ASCII (digits, '-', '.', true/false),
        // so the string stays UTF-8.
        _ => {
            push_number_cell(unsafe { out.as_mut_vec() }, v, kind);
        }
    }
}

/// A real value as its text with the field's decimals; empty when missing.
/// Rounds half away from zero through a scaled integer: exact float
/// formatting is the slowest step of writing a large run otherwise.
pub fn format_real(v: Option<f64>, decimals: usize) -> String {
    let mut s = String::with_capacity(24);
    push_real(&mut s, v, decimals);
    s
}

const POW10: [u64; 16] = {
    let mut p = [1u64; 16];
    let mut i = 1;
    while i < 16 {
        p[i] = p[i - 1] * 10;
        i += 1;
    }
    p
};

/// `format_real`, appended to `out`: digits written by hand, no
/// formatting machinery, no allocation (plots and CSV write millions).
pub fn push_real(out: &mut String, v: Option<f64>, decimals: usize) {
    // SAFETY: `push_real_bytes` appends ASCII only (digits, '-', '.'), so
    // the string stays UTF-8.
    push_real_bytes(unsafe { out.as_mut_vec() }, v, decimals);
}

/// `push_real` into bytes (a CSV row's buffer).
pub fn push_real_bytes(out: &mut Vec<u8>, v: Option<f64>, decimals: usize) {
    let Some(v) = v.filter(|v| v.is_finite()) else { return };
    if decimals >= POW10.len() {
        out.extend_from_slice(format!("{v:.decimals$}").as_bytes());
        return;
    }
    let x = v * POW10[decimals] as f64;
    if !(x.abs() < 9.0e15) {
        out.extend_from_slice(format!("{v:.decimals$}").as_bytes());
        return;
    }
    let n = round_half_away(x);
    if n < 0 {
        out.push(b'-');
    }
    let mut buf = itoa::Buffer::new();
    let digits = buf.format(n.unsigned_abs()).as_bytes();
    // The integer part, at least "0", then the decimals, zero-padded.
    let int_len = digits.len().saturating_sub(decimals);
    if int_len == 0 {
        out.push(b'0');
    } else {
        out.extend_from_slice(&digits[..int_len]);
    }
    if decimals > 0 {
        out.push(b'.');
        out.extend(std::iter::repeat_n(b'0', decimals.saturating_sub(digits.len())));
        out.extend_from_slice(&digits[int_len..]);
    }
}

/// A number's cell (an integer, a boolean, a real with `kind`'s decimals)
/// appended to `out`; false for text, which is left to the caller. A
/// number's text never needs CSV quoting (digits, '-', '.').
pub fn push_number_cell(out: &mut Vec<u8>, v: &Value, kind: Kind) -> bool {
    match (v, kind) {
        (Value::Text(_), _) => return false,
        (Value::Int(i), _) => out.extend_from_slice(itoa::Buffer::new().format(*i).as_bytes()),
        (Value::Bool(b), _) => out.extend_from_slice(if *b { b"true" } else { b"false" }),
        (Value::Real(r), Kind::Real(d)) => push_real_bytes(out, *r, d),
        (Value::Real(r), _) => push_real_bytes(out, *r, 6),
    }
    true
}

/// `x.round() as i64` for |x| < 2^53, without the call to libm's `round`:
/// the cast truncates, and `x - trunc(x)` is exact at these magnitudes.
pub fn round_half_away(x: f64) -> i64 {
    let t = x as i64;
    let frac = x - t as f64;
    t + i64::from(frac >= 0.5) - i64::from(frac <= -0.5)
}

/// A real value rounded to the field's decimals, for typed outputs (the
/// same figure as the CSV's but for ties at the last decimal).
pub fn rounded(v: Option<f64>, decimals: usize) -> Option<f64> {
    // Powers of ten as exact constants: `powi` costs a call per value, and
    // the writers round millions of them.
    const POW10: [f64; 16] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];
    let v = v.filter(|v| v.is_finite())?;
    let scale = POW10.get(decimals).copied().unwrap_or_else(|| 10f64.powi(decimals as i32));
    let r = (v * scale).round() / scale;
    // Huge values would overflow the scaling: keep them as they are.
    Some(if r.is_finite() { r + 0.0 } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The digits are those of the value rounded half away from zero at
    /// the decimals, as `f64::round` of the scaled value gives them.
    #[test]
    fn reals_match_the_rounded_scaled_value() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(0x2545_f491_4f6c_dd1du64);
        let mut next = || rng.next_u64();
        for k in 0..200_000 {
            let mag = 10f64.powi((next() % 14) as i32 - 5);
            let v = ((next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * mag;
            // Ties at every decimal place as well as random values.
            let v = if k % 7 == 0 { (v * 1000.0).round() / 1000.0 + 0.0005 } else { v };
            let d = (next() % 6) as usize;
            let scaled = (v * 10f64.powi(d as i32)).round();
            let sign = if scaled < 0.0 { "-" } else { "" };
            let n = scaled.abs() as u64;
            let p = 10u64.pow(d as u32);
            let want = if d == 0 { format!("{sign}{n}") } else { format!("{sign}{}.{:0d$}", n / p, n % p) };
            assert_eq!(format_real(Some(v), d), want, "{v} at {d}");
        }
    }

    #[test]
    fn reals_are_written_with_their_decimals() {
        assert_eq!(format_real(Some(1234.5678), 2), "1234.57");
        assert_eq!(format_real(Some(-0.0001), 3), "0.000");
        assert_eq!(format_real(Some(-2.5), 0), "-3");
        assert_eq!(format_real(Some(-0.05), 1), "-0.1");
        assert_eq!(format_real(Some(0.000123), 8), "0.00012300");
        assert_eq!(format_real(Some(7.0), 4), "7.0000");
        assert_eq!(format_real(None, 2), "");
        assert_eq!(format_real(Some(f64::NAN), 2), "");
        assert_eq!(format_real(Some(5.0e20), 2), "500000000000000000000.00");
        assert_eq!(format_real(Some(0.0), 0), "0");
        assert_eq!(format_real(Some(1005.0), 0), "1005");
        assert_eq!(format_real(Some(-12.0625), 4), "-12.0625");
        assert_eq!(format_real(Some(1.23456789), 20), format!("{:.20}", 1.23456789));
        // Against the standard formatter, away from ties.
        for k in 0..2000 {
            let v = (k as f64 - 1000.0) * 1.234567 + 0.000_123;
            for d in [0, 1, 2, 3, 5] {
                let frac = (v.abs() * 10f64.powi(d as i32)).fract();
                if (frac - 0.5).abs() > 1e-6 {
                    assert_eq!(format_real(Some(v), d), format!("{v:.d$}"), "{v} with {d}");
                }
            }
        }
        assert_eq!(rounded(Some(-0.0004), 3), Some(0.0));
        assert_eq!(rounded(Some(2.345678), 2), Some(2.35));
    }
}
