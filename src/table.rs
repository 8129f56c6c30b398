//! Numeric CSV tables with a header: reading with precise error positions, and writing.

use std::fmt;
use std::path::{Path, PathBuf};

/// An error in an input file, located by line (1-based, the header is line 1) and column.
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
        write!(f, "{}:{}", self.file.display(), self.line)?;
        if self.column > 0 {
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
        let err = |line: u64, column: usize, message: String| InputError {
            file: path.to_path_buf(),
            line,
            column,
            message,
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| err(0, 0, format!("cannot open: {e}")))?;
        let header = reader.headers().map_err(|e| err(1, 0, format!("cannot read header: {e}")))?.clone();
        let columns: Vec<String> = header.iter().map(str::to_string).collect();
        for (i, name) in columns.iter().enumerate() {
            if !required.contains(&name.as_str()) && !optional.contains(&name.as_str()) {
                let mut known: Vec<&str> = required.to_vec();
                known.extend_from_slice(optional);
                return Err(err(1, i + 1, format!("unknown column '{name}'; expected columns: {}", known.join(","))));
            }
            if columns[..i].contains(name) {
                return Err(err(1, i + 1, format!("column '{name}' appears twice")));
            }
        }
        if columns.first().map(String::as_str) != Some("time") {
            return Err(err(1, 1, "the first column must be 'time'".into()));
        }
        for name in required {
            if !columns.iter().any(|c| c == name) {
                return Err(err(1, 0, format!("missing required column '{name}'")));
            }
        }

        let mut rows: Vec<Vec<f64>> = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                err(line, 0, format!("malformed row: {e}"))
            })?;
            let line = record.position().map_or(0, |p| p.line());
            if record.len() != columns.len() {
                return Err(err(line, 0, format!("expected {} fields, found {}", columns.len(), record.len())));
            }
            let mut row = Vec::with_capacity(columns.len());
            for (i, field) in record.iter().enumerate() {
                let value: f64 = field
                    .parse()
                    .map_err(|_| err(line, i + 1, format!("'{field}' in column '{}' is not a number", columns[i])))?;
                if !value.is_finite() {
                    return Err(err(line, i + 1, format!("value in column '{}' is not finite", columns[i])));
                }
                row.push(value);
            }
            if let Some(previous) = rows.last() {
                if row[0] <= previous[0] {
                    return Err(err(line, 1, format!("time {} does not increase (previous {})", row[0], previous[0])));
                }
            }
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(err(1, 0, "no data rows".into()));
        }
        Ok(Table { columns, rows })
    }

    /// Writes the table with full float precision.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let mut writer = csv::Writer::from_path(path)?;
        writer.write_record(&self.columns)?;
        for row in &self.rows {
            writer.write_record(row.iter().map(|v| format!("{v:e}")))?;
        }
        writer.flush()
    }
}
