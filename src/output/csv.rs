//! CSV tables: a header row of field names, then one row per record,
//! appended as the run's paths finish, never held whole in memory.

use super::table::{cell, Field, Table, Value};
use std::fs::File;
use std::path::Path;

/// A sink for rows, fed by a producer.
pub type Emit<'e> = dyn FnMut(&[Value]) -> Result<(), String> + 'e;

fn words(e: ::csv::Error) -> String {
    match e.into_kind() {
        ::csv::ErrorKind::Io(io) => super::folder::io_words(&io),
        other => format!("{other:?}"),
    }
}

/// A CSV file being written: its header is out, rows follow.
pub struct CsvFile {
    w: ::csv::Writer<File>,
    fields: Vec<Field>,
}

impl CsvFile {
    pub fn create(fields: &[Field], path: &Path) -> Result<CsvFile, String> {
        let mut w = ::csv::Writer::from_path(path).map_err(words)?;
        w.write_record(fields.iter().map(|f| f.name)).map_err(words)?;
        Ok(CsvFile { w, fields: fields.to_vec() })
    }

    pub fn row(&mut self, values: &[Value]) -> Result<(), String> {
        assert_eq!(values.len(), self.fields.len(), "row has the wrong number of values");
        let fields = &self.fields;
        self.w.write_record(values.iter().zip(fields).map(|(v, f)| cell(v, f.kind))).map_err(words)
    }

    pub fn table(&mut self, table: &Table) -> Result<(), String> {
        table.rows.iter().try_for_each(|(values, _)| self.row(values))
    }

    /// Rows from a producer, straight to the file.
    pub fn rows(&mut self, produce: impl FnOnce(&mut Emit) -> Result<(), String>) -> Result<(), String> {
        produce(&mut |values: &[Value]| self.row(values))
    }

    pub fn finish(mut self) -> Result<(), String> {
        self.w.flush().map_err(|e| super::folder::io_words(&e))
    }
}

/// A whole table as one CSV file.
pub fn write(table: &Table, path: &Path) -> Result<(), String> {
    let mut f = CsvFile::create(&table.fields, path)?;
    f.table(table)?;
    f.finish()
}
