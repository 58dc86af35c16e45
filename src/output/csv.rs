//! CSV tables: a header row of field names, then one row per record.

use super::table::{format_real, Kind, Table, Value};
use std::path::Path;

pub fn write(table: &Table, path: &Path) -> Result<(), String> {
    let mut w = ::csv::Writer::from_path(path).map_err(|e| e.to_string())?;
    w.write_record(table.fields.iter().map(|f| f.name)).map_err(|e| e.to_string())?;
    for (values, _) in &table.rows {
        let cells = values.iter().zip(&table.fields).map(|(v, f)| match (v, f.kind) {
            (Value::Text(s), _) => s.clone(),
            (Value::Int(i), _) => i.to_string(),
            (Value::Bool(b), _) => b.to_string(),
            (Value::Real(r), Kind::Real(d)) => format_real(*r, d),
            (Value::Real(r), _) => format_real(*r, 6),
        });
        w.write_record(cells).map_err(|e| e.to_string())?;
    }
    w.flush().map_err(|e| e.to_string())
}
