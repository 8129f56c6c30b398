//! Numeric CSV tables with a header: reading with precise error positions, and writing.

use crate::atomic_file::AtomicFile;
use std::fmt;
use std::io::{Read, Seek};
use std::path::{Path, PathBuf};

/// An error in an input file, located by line (1-based, the header is line 1; 0 when the
/// file as a whole is meant) and column.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    pub file: PathBuf,
    pub line: u64,
    /// 1-based column, 0 when the error concerns the whole line or file.
    pub column: usize,
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
        }
        if self.line > 0 && self.column > 0 {
            write!(f, ":{}", self.column)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for InputError {}

/// A table of finite numbers with named columns; the first column is `time`,
/// strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        self.column_index(name).map(|i| self.rows.iter().map(|r| r[i]).collect())
    }

    /// Reads `path`. Every column must be in `required` or `optional`, every
    /// required one present, each only once.
    pub fn read(path: &Path, required: &[&str], optional: &[&str]) -> Result<Table, InputError> {
        let mut reader = TableReader::open(path, required, optional)?;
        let mut rows: Vec<Vec<f64>> = Vec::new();
        while let Some(row) = reader.next_row()? {
            rows.push(row.to_vec());
        }
        Ok(Table { columns: reader.columns, rows })
    }

    /// Writes the table with full float precision, atomically (see [`crate::atomic_file`]).
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let mut writer = TableWriter::create(path, &self.columns)?;
        for row in &self.rows {
            writer.write_row(row)?;
        }
        writer.commit()
    }
}

/// What the header line tells of the file's form; leaves `source` at its start.
struct Form {
    /// Lines end in CR LF.
    crlf: bool,
    /// A spreadsheet export of a comma-decimal locale: ';' between the columns and ',' as
    /// the decimal mark (the header has a ';' and no ',').
    spreadsheet: bool,
    /// The file holds nothing but white space.
    empty: bool,
}

fn form_of(source: &mut Box<dyn Rewind>) -> std::io::Result<Form> {
    let (mut header, mut byte) = (Vec::new(), [0u8]);
    // The header line is short: byte by byte reads no further than needed.
    while source.read(&mut byte)? == 1 && byte[0] != b'\n' {
        header.push(byte[0]);
    }
    let crlf = byte[0] == b'\n' && header.last() == Some(&b'\r');
    let mut empty = !header.iter().any(|b| !b.is_ascii_whitespace());
    if empty {
        // a blank first line: empty only if nothing follows
        let mut rest = Vec::new();
        source.read_to_end(&mut rest)?;
        empty = !rest.iter().any(|b| !b.is_ascii_whitespace());
    }
    source.rewind()?;
    Ok(Form { crlf, spreadsheet: header.contains(&b';') && !header.contains(&b','), empty })
}

/// The header's names as they are.
fn own_names(header: &[&str]) -> Result<Vec<String>, InputError> {
    Ok(header.iter().map(|c| c.to_string()).collect())
}

/// A source that can be read twice: a check pass, then the work.
pub trait Rewind: Read + Seek {}
impl<T: Read + Seek> Rewind for T {}

/// Reads a table row by row, with the checks and error positions of [`Table::read`], in
/// constant memory.
pub struct TableReader {
    file: PathBuf,
    /// The columns read (those ignored left out).
    pub columns: Vec<String>,
    /// Each file column's place in `columns`, None where it is ignored (not parsed).
    kept: Vec<Option<usize>>,
    /// The file's columns that are not read, by name, as the header gives them.
    pub ignored: Vec<String>,
    reader: csv::Reader<Box<dyn Rewind>>,
    record: csv::StringRecord,
    row: Vec<f64>,
    previous_time: Option<f64>,
    /// Data rows returned so far.
    pub rows_read: usize,
    /// Lines end in CR LF: the csv crate counts each record's LF with the next record.
    crlf: bool,
    /// Read as a spreadsheet export: ';' between the columns, ',' as the decimal mark.
    pub spreadsheet: bool,
    /// Per column read, `raw * scale + offset` (the units a header gives); empty: as read.
    conversions: Vec<(f64, f64)>,
}

impl TableReader {
    pub fn open(path: &Path, required: &[&str], optional: &[&str]) -> Result<TableReader, InputError> {
        Self::open_named(path, required, optional, own_names)
    }

    /// Reads `source`; errors name `path`.
    pub fn from_source(path: &Path, source: Box<dyn Rewind>, required: &[&str], optional: &[&str]) -> Result<TableReader, InputError> {
        Self::from_source_named(path, source, required, optional, own_names, false)
    }

    /// Reads `source` with the header's names passed through `names` first (its units
    /// taken off); a column neither required nor optional is refused.
    pub fn from_source_renamed(
        path: &Path,
        source: Box<dyn Rewind>,
        required: &[&str],
        optional: &[&str],
        names: impl FnOnce(&[&str]) -> Result<Vec<String>, InputError>,
    ) -> Result<TableReader, InputError> {
        Self::from_source_named(path, source, required, optional, names, false)
    }

    /// Reads `path`, the header's names first passed through `names` (a recording's
    /// logger names and units onto the expected names), then checked as in [`Self::open`],
    /// except that columns neither required nor optional are ignored: not parsed, and listed
    /// in `ignored` (a logger's file carries what its rig records besides).
    pub fn open_named(
        path: &Path,
        required: &[&str],
        optional: &[&str],
        names: impl FnOnce(&[&str]) -> Result<Vec<String>, InputError>,
    ) -> Result<TableReader, InputError> {
        let file = std::fs::File::open(path)
            .map_err(|e| InputError { file: path.to_path_buf(), line: 0, column: 0, message: format!("cannot open: {e}") })?;
        Self::from_source_named(path, Box::new(file), required, optional, names, true)
    }

    fn from_source_named(
        path: &Path,
        mut source: Box<dyn Rewind>,
        required: &[&str],
        optional: &[&str],
        names: impl FnOnce(&[&str]) -> Result<Vec<String>, InputError>,
        ignore_unknown: bool,
    ) -> Result<TableReader, InputError> {
        let err = |line: u64, column: usize, message: String| InputError { file: path.to_path_buf(), line, column, message };
        let Form { crlf, spreadsheet, empty } = form_of(&mut source).map_err(|e| err(1, 0, format!("cannot read header: {e}")))?;
        if empty {
            return Err(err(1, 0, "empty file: no header and no data".into()));
        }
        let delimiter = if spreadsheet { b';' } else { b',' };
        let mut reader = csv::ReaderBuilder::new().has_headers(true).delimiter(delimiter).trim(csv::Trim::All).from_reader(source);
        let header = reader.headers().map_err(|e| err(1, 0, format!("cannot read header: {e}")))?.clone();
        let all = names(&header.iter().collect::<Vec<_>>())?;
        let (mut columns, mut kept, mut ignored) = (Vec::new(), Vec::new(), Vec::new());
        for (i, name) in all.iter().enumerate() {
            if !required.contains(&name.as_str()) && !optional.contains(&name.as_str()) {
                if ignore_unknown {
                    kept.push(None);
                    ignored.push(header.get(i).unwrap_or(name).to_string());
                    continue;
                }
                let mut known: Vec<&str> = required.to_vec();
                known.extend_from_slice(optional);
                return Err(err(1, i + 1, format!("unknown column '{name}'; expected columns: {}", known.join(","))));
            }
            if columns.contains(name) {
                return Err(err(1, i + 1, format!("column '{name}' appears twice")));
            }
            kept.push(Some(columns.len()));
            columns.push(name.clone());
        }
        if all.first().map(String::as_str) != Some("time") {
            return Err(err(1, 1, "the first column must be 'time'".into()));
        }
        let missing: Vec<String> = required.iter().filter(|name| !columns.iter().any(|c| c == *name)).map(|name| format!("'{name}'")).collect();
        match missing.len() {
            0 => {}
            1 => return Err(err(1, 0, format!("missing required column {}", missing[0]))),
            _ => return Err(err(1, 0, format!("missing required columns {}", missing.join(", ")))),
        }
        Ok(TableReader {
            file: path.to_path_buf(),
            row: Vec::with_capacity(columns.len()),
            columns,
            kept,
            ignored,
            reader,
            record: csv::StringRecord::new(),
            previous_time: None,
            rows_read: 0,
            crlf,
            spreadsheet,
            conversions: vec![],
        })
    }

    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Rows converted, column by column in `columns` order, by `raw * scale + offset`.
    pub fn converted(mut self, conversions: Vec<(f64, f64)>) -> Self {
        assert_eq!(conversions.len(), self.columns.len(), "one conversion per column read");
        self.conversions = conversions;
        self
    }

    /// The 1-based file column of column `name` read (0 if there is none).
    pub fn file_column(&self, name: &str) -> usize {
        self.column_index(name).and_then(|c| self.kept.iter().position(|k| *k == Some(c))).map_or(0, |i| i + 1)
    }

    pub fn error(&self, line: u64, column: usize, message: String) -> InputError {
        InputError { file: self.file.clone(), line, column, message }
    }

    /// The file line of the row last returned (the header is line 1).
    pub fn line(&self) -> u64 {
        match self.record.position() {
            Some(p) if self.crlf && p.record() > 0 => p.line() + 1,
            Some(p) => p.line(),
            None => 0,
        }
    }

    /// The next row: finite numbers, time strictly increasing; `None` at the end. A table
    /// without data rows is an error.
    pub fn next_row(&mut self) -> Result<Option<&[f64]>, InputError> {
        let more = self.reader.read_record(&mut self.record).map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            self.error(line, 0, format!("malformed row: {e}"))
        })?;
        if !more {
            return if self.rows_read == 0 { Err(self.error(1, 0, "no data rows".into())) } else { Ok(None) };
        }
        let line = self.line();
        if self.record.len() != self.kept.len() {
            return Err(self.error(line, 0, format!("expected {} fields, found {}", self.kept.len(), self.record.len())));
        }
        self.row.clear();
        for (j, field) in self.record.iter().enumerate() {
            let Some(i) = self.kept[j] else { continue };
            let parsed = if self.spreadsheet { field.replace(',', ".").parse() } else { field.parse() };
            let value: f64 = match parsed {
                Ok(v) => v,
                Err(_) => return Err(self.error(line, j + 1, format!("'{field}' in column '{}' is not a number", self.columns[i]))),
            };
            if !value.is_finite() {
                return Err(self.error(line, j + 1, format!("value in column '{}' is not finite", self.columns[i])));
            }
            self.row.push(match self.conversions.get(i) {
                Some((scale, offset)) => value * scale + offset,
                None => value,
            });
        }
        if let Some(previous) = self.previous_time {
            if self.row[0] == previous {
                return Err(self.error(line, 1, format!("time {} does not increase: it repeats the previous row's", self.row[0])));
            }
            if self.row[0] < previous {
                return Err(self.error(line, 1, format!("time {} does not increase (previous {previous})", self.row[0])));
            }
        }
        self.previous_time = Some(self.row[0]);
        self.rows_read += 1;
        Ok(Some(&self.row))
    }

    /// Back to the first data row, for a second pass.
    pub fn rewind(&mut self) -> Result<(), InputError> {
        let mut position = csv::Position::new();
        position.set_byte(0).set_line(1).set_record(0);
        self.reader.seek(position).map_err(|e| self.error(0, 0, format!("cannot reread: {e}")))?;
        self.reader.read_record(&mut self.record).map_err(|e| self.error(1, 0, format!("cannot reread the header: {e}")))?;
        self.previous_time = None;
        self.rows_read = 0;
        Ok(())
    }
}

/// Writes a table row by row to a temporary that replaces the target on [`TableWriter::commit`].
pub struct TableWriter {
    writer: csv::Writer<AtomicFile>,
    field: String,
}

impl TableWriter {
    pub fn create(path: &Path, columns: &[impl AsRef<[u8]>]) -> std::io::Result<TableWriter> {
        let mut writer = csv::Writer::from_writer(AtomicFile::create(path)?);
        writer.write_record(columns)?;
        Ok(TableWriter { writer, field: String::new() })
    }

    /// One row, every value with full float precision.
    pub fn write_row(&mut self, row: &[f64]) -> std::io::Result<()> {
        use std::fmt::Write;
        for value in row {
            self.field.clear();
            write!(self.field, "{value:e}").expect("writing to a String");
            self.writer.write_field(&self.field)?;
        }
        // An empty record ends the one built field by field.
        Ok(self.writer.write_record(None::<&[u8]>)?)
    }

    pub fn commit(self) -> std::io::Result<()> {
        self.writer.into_inner().map_err(|e| e.into_error())?.commit()
    }
}

/// A number for a message: plain between 1e-3 and 1e6, else in e-notation, with at most
/// five significant digits (`1e-300`, `0.0234`, `1.3139e9`).
pub fn show(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = format!("{x:.4e}");
    let (mantissa, exponent) = e.split_once('e').expect("e-notation");
    let exponent: i32 = exponent.parse().expect("integer exponent");
    let trim = |s: &str| if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s.to_string() };
    if (-3..6).contains(&exponent) {
        trim(&format!("{:.*}", (4 - exponent).max(0) as usize, x))
    } else {
        format!("{}e{exponent}", trim(mantissa))
    }
}
