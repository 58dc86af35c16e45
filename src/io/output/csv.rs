//! CSV tables: a header row of field names, then one row per record,
//! appended as the run's paths finish, never held whole in memory.

use super::table::{formula_like, push_cell, Field, Kind, Table, Value};
use crate::io::output::error::WriteError;
use std::fs::File;
use std::path::Path;

/// A sink for rows, fed by a producer. A row comes in parts, one after the
/// other, so that what a run of rows shares (the path, the scenario) is
/// computed once for all of them.
pub type Emit<'e> = dyn FnMut(&[&[Value]]) -> Result<(), WriteError> + 'e;

fn words(e: ::csv::Error) -> WriteError {
    match e.into_kind() {
        ::csv::ErrorKind::Io(io) => io.into(),
        other => WriteError::Content(format!("{other:?}")),
    }
}

/// A CSV file being written: its header is out, rows follow.
pub struct CsvFile {
    w: ::csv::Writer<File>,
    fields: Vec<Field>,
    /// One cell's text, reused for every cell.
    buf: String,
}

impl CsvFile {
    pub fn create(fields: &[Field], path: &Path) -> Result<CsvFile, WriteError> {
        let mut w = ::csv::Writer::from_path(path).map_err(words)?;
        w.write_record(fields.iter().map(|f| f.name)).map_err(words)?;
        Ok(CsvFile { w, fields: fields.to_vec(), buf: String::with_capacity(64) })
    }

    pub fn row(&mut self, values: &[Value]) -> Result<(), WriteError> {
        self.row_of_parts(&[values])
    }

    /// A row given in parts, written as one.
    pub fn row_of_parts(&mut self, parts: &[&[Value]]) -> Result<(), WriteError> {
        let n: usize = parts.iter().map(|p| p.len()).sum();
        assert_eq!(n, self.fields.len(), "row has the wrong number of values");
        for (v, f) in parts.iter().flat_map(|p| p.iter()).zip(&self.fields) {
            self.buf.clear();
            if let (Kind::UserText, Value::Text(t)) = (f.kind, v) {
                if formula_like(t) {
                    self.buf.push('\'');
                }
            }
            push_cell(&mut self.buf, v, f.kind);
            self.w.write_field(&self.buf).map_err(words)?;
        }
        // An empty record after its fields ends the row.
        self.w.write_record(None::<&[u8]>).map_err(words)
    }

    pub fn table(&mut self, table: &Table) -> Result<(), WriteError> {
        table.rows.iter().try_for_each(|(values, _)| self.row(values))
    }

    /// Rows from a producer, straight to the file.
    pub fn rows(&mut self, produce: impl FnOnce(&mut Emit) -> Result<(), WriteError>) -> Result<(), WriteError> {
        produce(&mut |parts: &[&[Value]]| self.row_of_parts(parts))
    }

    pub fn finish(mut self) -> Result<(), WriteError> {
        Ok(self.w.flush()?)
    }
}

/// A whole table as one CSV file.
pub fn write(table: &Table, path: &Path) -> Result<(), WriteError> {
    let mut f = CsvFile::create(&table.fields, path)?;
    f.table(table)?;
    f.finish()
}
