//! CSV tables: a header row of field names, then one row per record,
//! appended as the run's paths finish, never held whole in memory.
//!
//! Rows are formatted here, as text into a byte buffer, and a file only
//! appends the bytes: the largest tables (speeds.csv, profiles.csv) are
//! formatted on the worker threads a chunk of paths at a time. Which cells
//! are quoted is csv-core's rule (a comma, a quote, CR or LF), and the
//! files are what the `csv` crate's default writer would write.

use super::table::{formula_like, push_cell, push_number_cell, Field, Kind, Table, Value};
use crate::io::output::error::WriteError;
use std::fs::File;
use std::io::Write;
use std::path::Path;

/// A sink for rows that share their first values (the path, the scenario):
/// `head` gives the values that begin every row until the next `head`,
/// `row` the rest of one row. What the rows share is formatted once.
pub trait Rows {
    fn head(&mut self, values: &[Value]);
    fn row(&mut self, values: &[Value]);
}

/// CSV text of rows of `fields`, into a byte buffer.
pub struct CsvText {
    fields: Vec<Field>,
    quoting: csv_core::Writer,
    /// One cell's text, reused for every cell.
    cell: String,
    /// The current head's cells, each followed by its comma.
    head: Vec<u8>,
    head_fields: usize,
    text: Vec<u8>,
}

impl CsvText {
    pub fn new(fields: &[Field]) -> CsvText {
        CsvText {
            fields: fields.to_vec(),
            quoting: csv_core::Writer::new(),
            cell: String::with_capacity(64),
            head: Vec::new(),
            head_fields: 0,
            text: Vec::with_capacity(1 << 16),
        }
    }

    /// The text so far, taken (the buffer is left empty).
    pub fn take(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.text)
    }

    /// One cell as the `csv` crate writes it: quoted where csv-core's rule
    /// says, quotes doubled; a row of one empty cell is `""`.
    fn push_text(out: &mut Vec<u8>, quoting: &csv_core::Writer, text: &[u8], alone: bool) {
        if (alone && text.is_empty()) || quoting.should_quote(text) {
            out.push(b'"');
            for &b in text {
                if b == b'"' {
                    out.push(b'"');
                }
                out.push(b);
            }
            out.push(b'"');
        } else {
            out.extend_from_slice(text);
        }
    }

    /// Formats `values` (for the fields from `first` on) into `out`, each
    /// cell followed by a comma.
    fn push_cells(&mut self, values: &[Value], first: usize, to_head: bool) {
        let alone = self.fields.len() == 1;
        for (v, f) in values.iter().zip(&self.fields[first..]) {
            // A number goes straight into the row: its text never needs
            // quoting (only a row of one empty cell does, hence not alone).
            let out = if to_head { &mut self.head } else { &mut self.text };
            if !alone && push_number_cell(out, v, f.kind) {
                out.push(b',');
                continue;
            }
            self.cell.clear();
            if let (Kind::UserText, Value::Text(t)) = (f.kind, v) {
                if formula_like(t) {
                    self.cell.push('\'');
                }
            }
            push_cell(&mut self.cell, v, f.kind);
            let out = if to_head { &mut self.head } else { &mut self.text };
            Self::push_text(out, &self.quoting, self.cell.as_bytes(), alone);
            out.push(b',');
        }
    }

    /// One whole row.
    pub fn record(&mut self, values: &[Value]) {
        assert_eq!(values.len(), self.fields.len(), "row has the wrong number of values");
        self.push_cells(values, 0, false);
        self.end_row();
    }

    /// The header: the field names.
    fn header(&mut self) {
        let alone = self.fields.len() == 1;
        for f in &self.fields {
            Self::push_text(&mut self.text, &self.quoting, f.name.as_bytes(), alone);
            self.text.push(b',');
        }
        self.end_row();
    }

    /// Replaces the row's last comma by the line's end.
    fn end_row(&mut self) {
        match self.text.last_mut() {
            Some(last @ b',') => *last = b'\n',
            _ => self.text.push(b'\n'),
        }
    }
}

impl Rows for CsvText {
    fn head(&mut self, values: &[Value]) {
        self.head.clear();
        self.head_fields = values.len();
        self.push_cells(values, 0, true);
    }

    fn row(&mut self, values: &[Value]) {
        assert_eq!(self.head_fields + values.len(), self.fields.len(), "row has the wrong number of values");
        self.text.extend_from_slice(&self.head);
        self.push_cells(values, self.head_fields, false);
        self.end_row();
    }
}

/// Paths whose rows are formatted as one piece of work.
const FORMAT_PATHS: usize = 16;

/// A CSV file being written: its header is out, rows follow.
pub struct CsvFile {
    out: std::io::BufWriter<File>,
    text: CsvText,
}

impl CsvFile {
    pub fn create(fields: &[Field], path: &Path) -> Result<CsvFile, WriteError> {
        let mut out = std::io::BufWriter::with_capacity(1 << 16, File::create(path)?);
        let mut text = CsvText::new(fields);
        text.header();
        out.write_all(&text.take())?;
        Ok(CsvFile { out, text })
    }

    pub fn row(&mut self, values: &[Value]) -> Result<(), WriteError> {
        self.text.record(values);
        self.flush_text()
    }

    pub fn table(&mut self, table: &Table) -> Result<(), WriteError> {
        for (values, _) in &table.rows {
            self.text.record(values);
        }
        self.flush_text()
    }

    /// The rows `produce` makes of `results`, formatted on the worker
    /// threads `FORMAT_PATHS` paths at a time and appended in order.
    pub fn append_formatted<T: Sync>(
        &mut self,
        results: &[T],
        produce: impl Fn(&[T], &mut dyn Rows) + Sync,
    ) -> Result<(), WriteError> {
        use rayon::prelude::*;
        // A few pieces at a time, so that a chunk's text is never held whole.
        for batch in results.chunks(FORMAT_PATHS * rayon::current_num_threads().max(1)) {
            let fields = &self.text.fields;
            let texts: Vec<Vec<u8>> = batch
                .par_chunks(FORMAT_PATHS)
                .map(|part| {
                    let mut text = CsvText::new(fields);
                    produce(part, &mut text);
                    text.take()
                })
                .collect();
            texts.iter().try_for_each(|t| self.out.write_all(t))?;
        }
        Ok(())
    }

    fn flush_text(&mut self) -> Result<(), WriteError> {
        self.out.write_all(&self.text.text)?;
        self.text.text.clear();
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), WriteError> {
        Ok(self.out.flush()?)
    }
}

/// A whole table as one CSV file.
pub fn write(table: &Table, path: &Path) -> Result<(), WriteError> {
    let mut f = CsvFile::create(&table.fields, path)?;
    f.table(table)?;
    f.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::output::table::Kind;

    fn field(name: &'static str, kind: Kind) -> Field {
        Field { name, kind, applies: crate::io::output::table::Applies::Always }
    }

    /// The text is the `csv` crate's, byte for byte: quoting, doubled
    /// quotes, empty cells, a row of one empty cell, formula-like text.
    #[test]
    fn rows_are_the_csv_crates() {
        let fields = [field("id", Kind::UserText), field("note", Kind::Text), field("v", Kind::Real(2))];
        let rows: Vec<Vec<Value>> = vec![
            vec!["p1".into(), "plain".into(), Some(1.005).into()],
            vec!["a,b".into(), "say \"hi\"".into(), None::<f64>.into()],
            vec!["=1+1".into(), "line\nbreak".into(), Some(-3.0).into()],
            vec!["".into(), "".into(), Some(0.0).into()],
            vec!["cr\r".into(), " space ".into(), Some(12345.678).into()],
        ];
        let mut ours = CsvText::new(&fields);
        ours.header();
        let mut theirs = ::csv::Writer::from_writer(Vec::new());
        theirs.write_record(fields.iter().map(|f| f.name)).unwrap();
        for r in &rows {
            ours.record(r);
            let cells: Vec<String> = r
                .iter()
                .zip(&fields)
                .map(|(v, f)| {
                    let mut s = String::new();
                    if let (Kind::UserText, Value::Text(t)) = (f.kind, v) {
                        if formula_like(t) {
                            s.push('\'');
                        }
                    }
                    push_cell(&mut s, v, f.kind);
                    s
                })
                .collect();
            theirs.write_record(&cells).unwrap();
        }
        assert_eq!(String::from_utf8(ours.take()).unwrap(), String::from_utf8(theirs.into_inner().unwrap()).unwrap());
        // One field: an empty cell is quoted, so the row is not blank.
        let one = [field("only", Kind::Text)];
        let mut ours = CsvText::new(&one);
        ours.record(&["".into()]);
        let mut theirs = ::csv::Writer::from_writer(Vec::new());
        theirs.write_record([""]).unwrap();
        assert_eq!(ours.take(), theirs.into_inner().unwrap());
        // A number of one field, missing, likewise.
        let one = [field("only", Kind::Real(2))];
        let mut ours = CsvText::new(&one);
        ours.record(&[None::<f64>.into()]);
        ours.record(&[Some(-0.5).into()]);
        let mut theirs = ::csv::Writer::from_writer(Vec::new());
        theirs.write_record([""]).unwrap();
        theirs.write_record(["-0.50"]).unwrap();
        assert_eq!(ours.take(), theirs.into_inner().unwrap());
        // Whole numbers, booleans and reals beside text, straight into the row.
        let mixed = [field("n", Kind::Int), field("ok", Kind::Bool), field("v", Kind::Real(3)), field("t", Kind::Text)];
        let mut ours = CsvText::new(&mixed);
        ours.record(&[Value::Int(-42), true.into(), Some(2.0005).into(), "a\"b".into()]);
        ours.record(&[Value::Int(i64::MIN), false.into(), None::<f64>.into(), "".into()]);
        assert_eq!(ours.take(), b"-42,true,2.001,\"a\"\"b\"\n-9223372036854775808,false,,\n".to_vec());
    }

    /// Rows given as a head and the rest are the same rows written whole.
    #[test]
    fn a_head_and_its_rows_are_whole_rows() {
        let fields = [field("path", Kind::UserText), field("i", Kind::Int), field("x", Kind::Real(1))];
        let mut parts = CsvText::new(&fields);
        let mut whole = CsvText::new(&fields);
        for (path, n) in [("p,1", 3), ("p2", 2)] {
            parts.head(&[path.into()]);
            for i in 0..n {
                parts.row(&[Value::Int(i), Some(i as f64 / 3.0).into()]);
                whole.record(&[path.into(), Value::Int(i), Some(i as f64 / 3.0).into()]);
            }
        }
        let text = parts.take();
        assert_eq!(text, whole.take());
        assert!(String::from_utf8(text).unwrap().starts_with("\"p,1\",0,0.0\n\"p,1\",1,0.3\n"));
    }
}
