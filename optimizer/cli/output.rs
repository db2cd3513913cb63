//! Output style: plain aligned tables on stdout, or one JSON document.

use std::io::Write;

/// A table with a header row; the leading text columns are left-aligned, the rest (numbers)
/// right-aligned.
pub struct Table {
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
    left_columns: usize,
}

impl Table {
    /// A table with these column headers.
    pub fn new<I: IntoIterator<Item = S>, S: Into<String>>(headers: I) -> Self {
        Self {
            headers: headers.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
            left_columns: 1,
        }
    }

    /// Left-aligns the first `n` columns.
    pub fn left_aligned(mut self, n: usize) -> Self {
        self.left_columns = n;
        self
    }

    /// Appends a row.
    pub fn push<I: IntoIterator<Item = S>, S: Into<String>>(&mut self, row: I) {
        self.rows.push(row.into_iter().map(Into::into).collect());
    }

    /// Writes the table.
    pub fn write(&self, out: &mut dyn Write) -> std::io::Result<()> {
        let columns = self.headers.len();
        let mut widths: Vec<usize> = self.headers.iter().map(|h| h.chars().count()).collect();
        for row in &self.rows {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let line = |cells: &[String], out: &mut dyn Write| -> std::io::Result<()> {
            let mut text = String::new();
            for (i, cell) in cells.iter().enumerate().take(columns) {
                let pad = widths[i].saturating_sub(cell.chars().count());
                if i > 0 {
                    text.push_str("  ");
                }
                if i < self.left_columns {
                    text.push_str(cell);
                    text.push_str(&" ".repeat(pad));
                } else {
                    text.push_str(&" ".repeat(pad));
                    text.push_str(cell);
                }
            }
            writeln!(out, "{}", text.trim_end())
        };
        line(&self.headers, out)?;
        for row in &self.rows {
            line(row, out)?;
        }
        Ok(())
    }
}

/// Rounds values below f64 resolution relative to `scale` to exactly 0 (and −0 to 0), so
/// that an undamped mode prints as ζ = 0 rather than as rounding noise.
pub fn clean(value: f64, scale: f64) -> f64 {
    if value.abs() <= 1e-14 * scale.abs().max(1.0) {
        0.0
    } else {
        value
    }
}

/// Writes one JSON document and a newline.
pub fn write_json<T: serde::Serialize + ?Sized>(
    out: &mut dyn Write,
    value: &T,
) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, value)?;
    writeln!(out)
}

/// A number with a fixed count of decimals, or "—" when absent.
pub fn fixed(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) => format!("{v:.decimals$}"),
        None => "—".to_string(),
    }
}

/// The command line as the user would type it (`cabledamp` and the arguments), for reports.
pub fn command_line() -> String {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect();
    format!("cabledamp {}", args.join(" "))
}

/// The `--out DIR` of a command, checked and staged before the computation that fills it
/// (None without the flag).
pub fn staged_out(
    dir: Option<&std::path::Path>,
) -> Result<Option<crate::export::write::OutputDir>, super::error::CliError> {
    dir.map(crate::export::write::OutputDir::prepare)
        .transpose()
        .map_err(super::error::CliError::output("--out"))
}
