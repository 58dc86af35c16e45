//! An ESRI ASCII grid's cells, checked as text before GDAL reads them:
//! GDAL takes "1234.5abc" as 1234.5 and "abc" as 0, so that a damaged file
//! would pass for terrain (or blame the terrain for the file).

use std::io::{BufRead, BufReader, Read};

/// The longest a cell's text may be: a float's digits, a sign, an exponent.
const LONGEST_CELL: usize = 64;

/// The first cell of the grid at `path` (of `cols` x `rows` cells, as its
/// header says) that is no number, or a count that differs from the
/// header's, in words; None where every cell reads as a number.
///
/// ```
/// use runout::io::input::text_grid::first_bad_cell;
/// let dir = tempfile::tempdir().unwrap();
/// let f = dir.path().join("dem.asc");
/// let header = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 5\nNODATA_value -9999\n";
/// std::fs::write(&f, format!("{header}1 2 3\n4 5 -9999\n")).unwrap();
/// assert_eq!(first_bad_cell(&f, 3, 2).unwrap(), None);
/// std::fs::write(&f, format!("{header}1 2 3\n4 1234.5abc 6\n")).unwrap();
/// assert_eq!(
///     first_bad_cell(&f, 3, 2).unwrap().unwrap(),
///     "the cell of row 2, column 2 reads '1234.5abc', which is no number"
/// );
/// std::fs::write(&f, format!("{header}1 2 3\n4 5\n")).unwrap();
/// assert_eq!(first_bad_cell(&f, 3, 2).unwrap().unwrap(), "it holds 5 cells where its header gives 3 x 2 = 6");
/// ```
pub fn first_bad_cell(path: &std::path::Path, cols: usize, rows: usize) -> std::io::Result<Option<String>> {
    let mut reader = BufReader::with_capacity(1 << 20, std::fs::File::open(path)?);
    // The header: lines whose first word is a key, not a number.
    let mut line = Vec::new();
    loop {
        line.clear();
        let n = (&mut reader).take(4096).read_until(b'\n', &mut line)?;
        let first = line.split(|b| b.is_ascii_whitespace()).find(|w| !w.is_empty()).unwrap_or(b"");
        let is_key = first.first().is_some_and(|b| b.is_ascii_alphabetic()) && !is_number(first);
        if n == 0 || !is_key {
            break;
        }
    }
    let expected = cols * rows;
    let mut count = 0usize;
    let mut cell = Vec::with_capacity(LONGEST_CELL);
    let check = |cell: &[u8], count: &mut usize| -> Option<String> {
        *count += 1;
        if *count > expected {
            return None;
        }
        (!is_number(cell)).then(|| {
            let (row, col) = ((*count - 1) / cols + 1, (*count - 1) % cols + 1);
            format!("the cell of row {row}, column {col} reads '{}', which is no number", shown(cell))
        })
    };
    // The line read after the header holds the first cells; where it was
    // cut (4096 bytes), its last word goes on below.
    let cut = line.last().is_some_and(|b| !b.is_ascii_whitespace());
    let mut words: Vec<&[u8]> = line.split(|b| b.is_ascii_whitespace()).filter(|w| !w.is_empty()).collect();
    if cut {
        cell.extend_from_slice(words.pop().unwrap_or(b""));
    }
    for word in words {
        if let Some(bad) = check(word, &mut count) {
            return Ok(Some(bad));
        }
    }
    loop {
        let buf = reader.fill_buf()?;
        if buf.is_empty() {
            break;
        }
        let len = buf.len();
        for &b in buf {
            if b.is_ascii_whitespace() {
                if !cell.is_empty() {
                    if let Some(bad) = check(&cell, &mut count) {
                        return Ok(Some(bad));
                    }
                    cell.clear();
                }
            } else if cell.len() < LONGEST_CELL {
                cell.push(b);
            } else {
                let at = count + 1;
                return Ok(Some(format!(
                    "the cell of row {}, column {} is more than {LONGEST_CELL} characters long, which is no number",
                    (at - 1) / cols + 1,
                    (at - 1) % cols + 1
                )));
            }
        }
        reader.consume(len);
    }
    if !cell.is_empty() {
        if let Some(bad) = check(&cell, &mut count) {
            return Ok(Some(bad));
        }
    }
    Ok((count != expected)
        .then(|| format!("it holds {count} cells where its header gives {cols} x {rows} = {expected}")))
}

/// A finite number as Rust reads one (no trailing letters; no "inf" or "nan").
fn is_number(word: &[u8]) -> bool {
    std::str::from_utf8(word).ok().and_then(|w| w.parse::<f64>().ok()).is_some_and(f64::is_finite)
}

/// A cell's text for a message: printable, at most 20 characters.
fn shown(word: &[u8]) -> String {
    let text: String = String::from_utf8_lossy(word).chars().map(|c| if c.is_control() { '?' } else { c }).collect();
    if text.chars().count() > 20 {
        text.chars().take(20).collect::<String>() + "..."
    } else {
        text
    }
}
