//! CSV tables: a header row of field names, then one row per record.

use super::table::{cell, Field, Table, Value};
use std::path::Path;

/// A sink for rows, fed by a producer: large tables are written as they are
/// made, never held whole in memory.
pub type Emit<'e> = dyn FnMut(&[Value]) -> Result<(), String> + 'e;

pub fn write(table: &Table, path: &Path) -> Result<(), String> {
    write_rows(&table.fields, path, |emit| table.rows.iter().try_for_each(|(values, _)| emit(values)))
}

pub fn write_rows(
    fields: &[Field],
    path: &Path,
    produce: impl FnOnce(&mut Emit) -> Result<(), String>,
) -> Result<(), String> {
    let words = |e: ::csv::Error| match e.into_kind() {
        ::csv::ErrorKind::Io(io) => super::folder::io_words(&io),
        other => format!("{other:?}"),
    };
    let mut w = ::csv::Writer::from_path(path).map_err(words)?;
    w.write_record(fields.iter().map(|f| f.name)).map_err(words)?;
    let mut emit = |values: &[Value]| {
        assert_eq!(values.len(), fields.len(), "row has the wrong number of values");
        let cells = values.iter().zip(fields).map(|(v, f)| cell(v, f.kind));
        w.write_record(cells).map_err(words)
    };
    produce(&mut emit)?;
    w.flush().map_err(|e| super::folder::io_words(&e))
}
