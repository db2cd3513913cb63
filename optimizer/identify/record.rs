//! A measured record as `identify modes` reads it: a CSV with a header, the first column
//! `time_s` (uniform sampling) unless the sampling rate is given, then one column per channel.

/// A uniformly sampled record.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Samples per second.
    pub sample_hz: f64,
    /// The channels' names, as the header gives them.
    pub names: Vec<String>,
    /// One series per channel.
    pub channels: Vec<Vec<f64>>,
}

/// The most samples a record may hold, over all channels.
pub const MAX_SAMPLES: usize = 50_000_000;

/// The sampling is uniform when every step is within this of the mean step, relative.
const UNIFORM_TOL: f64 = 1e-3;

/// Reads a record from CSV text; `sample_hz`: the rate when the file has no `time_s` column.
/// Messages name the row (1-based, the header is row 1) and the column.
pub fn read_csv(text: &str, sample_hz: Option<f64>) -> Result<Record, String> {
    let table = read_table(text)?;
    let names = &table.names;
    let timed = names.first().is_some_and(|n| n == "time_s");
    match (timed, sample_hz) {
        (true, Some(_)) => {
            return Err("--sampling-hz: the record has a time_s column; leave it out".into());
        }
        (false, None) => {
            return Err(format!(
                "row 1: the first column is `{}`, not `time_s`: give the record's times, or --sampling-hz",
                names.first().map_or("", String::as_str)
            ));
        }
        _ => {}
    }
    let first = usize::from(timed);
    if names.len() <= first {
        return Err("row 1: the record has no channel column".into());
    }
    let count = table.rows();
    if count < 2 {
        return Err(format!(
            "{count} sample(s): a record needs at least two (and for identification many cycles)"
        ));
    }
    let sample_hz = match sample_hz {
        Some(f) => f,
        None => uniform_rate(&table.columns[0], 0)?,
    };
    Ok(Record {
        sample_hz,
        names: names[first..].to_vec(),
        channels: table.columns[first..].to_vec(),
    })
}

/// The position along the chord a channel's name carries, m: a last `_` followed by a number
/// and `m` (`a_2.01m` → 2.01); None otherwise.
pub fn channel_position_m(name: &str) -> Option<f64> {
    let (_, tail) = name.rsplit_once('_')?;
    let x: f64 = tail.strip_suffix('m')?.parse().ok()?;
    (x.is_finite() && x >= 0.0).then_some(x)
}

/// A CSV file's numbers by column, as [`read_table`] reads them.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The header's names.
    pub names: Vec<String>,
    /// One series per column.
    pub columns: Vec<Vec<f64>>,
    /// The file's row (1-based, the header row 1) of each data row.
    pub file_rows: Vec<usize>,
}

impl Table {
    /// How many data rows.
    pub fn rows(&self) -> usize {
        self.file_rows.len()
    }

    /// The index of the column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Reads a CSV of numbers with a header: every cell a finite number, every row as long as
/// the header, names unique and not empty; at most [`MAX_SAMPLES`] numbers. Messages name
/// the row (1-based, the header is row 1) and the column.
pub fn read_table(text: &str) -> Result<Table, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the record is empty (no header)")?;
    let names: Vec<String> = header.split(',').map(|h| h.trim().to_string()).collect();
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(format!("row 1, column {}: an empty column name", i + 1));
        }
        if names[..i].contains(n) {
            return Err(format!("row 1, column {}: `{n}` is named twice", i + 1));
        }
    }
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut file_rows = Vec::new();
    for (row, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(format!(
                "row {}: {} values for {} columns",
                row + 1,
                cells.len(),
                names.len()
            ));
        }
        for (col, cell) in cells.iter().enumerate() {
            let value: f64 = cell.parse().map_err(|_| {
                format!(
                    "row {}, column {} ({}): `{}` is not a number",
                    row + 1,
                    col + 1,
                    names[col],
                    crate::case::rules::printable(cell)
                )
            })?;
            if !value.is_finite() {
                return Err(format!(
                    "row {}, column {} ({}): {value} is not a finite number",
                    row + 1,
                    col + 1,
                    names[col]
                ));
            }
            columns[col].push(value);
        }
        file_rows.push(row + 1);
        if columns.len() * file_rows.len() > MAX_SAMPLES {
            return Err(format!("more than {MAX_SAMPLES} samples"));
        }
    }
    Ok(Table {
        names,
        columns,
        file_rows,
    })
}

/// The rate of uniformly spaced, increasing times; a step off the mean is refused by row,
/// `first_row` being the data row index of `times[0]` (0: the file's row 2).
pub fn uniform_rate(times: &[f64], first_row: usize) -> Result<f64, String> {
    let n = times.len();
    let dt = (times[n - 1] - times[0]) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err("column 1 (time_s): the times do not increase".into());
    }
    for (i, w) in times.windows(2).enumerate() {
        let step = w[1] - w[0];
        if (step - dt).abs() > UNIFORM_TOL * dt {
            return Err(format!(
                "row {}, column 1 (time_s): a step of {step:e} s where the record's is {dt:e} s: the sampling must be uniform",
                first_row + i + 3
            ));
        }
    }
    Ok(1.0 / dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_timed_record_reads_and_bad_ones_are_refused_by_row_and_column() {
        let r = read_csv("time_s,a_2.01m,a_mid\n0,1,2\n0.01,3,4\n0.02,5,6\n", None).unwrap();
        assert!((r.sample_hz - 100.0).abs() < 1e-9);
        assert_eq!(r.names, vec!["a_2.01m", "a_mid"]);
        assert_eq!(r.channels[1], vec![2.0, 4.0, 6.0]);
        let r = read_csv("a\n1\n2\n", Some(50.0)).unwrap();
        assert_eq!(r.sample_hz, 50.0);
        let refused = |text: &str, rate: Option<f64>, want: &str| {
            let e = read_csv(text, rate).unwrap_err();
            assert!(e.contains(want), "{want}: {e}");
        };
        refused(
            "time_s,a\n0,1\n0.01,x\n",
            None,
            "row 3, column 2 (a): `x` is not a number",
        );
        refused(
            "time_s,a\n0,1\n0.01,NaN\n",
            None,
            "row 3, column 2 (a): NaN",
        );
        refused(
            "time_s,a\n0,1\n0.01,1\n0.05,1\n",
            None,
            "column 1 (time_s): a step of",
        );
        refused("time_s,a\n0,1\n", None, "1 sample(s)");
        refused(
            "time_s,a\n0,1\n0.01\n",
            None,
            "row 3: 1 values for 2 columns",
        );
        refused("a,b\n1,2\n", None, "not `time_s`");
        refused("time_s,a,a\n0,1,2\n", None, "named twice");
        refused("time_s,a\n0,1\n0.01,2\n", Some(100.0), "--sampling-hz");
        refused("", None, "empty");
    }

    #[test]
    fn a_channel_name_carries_its_position() {
        assert_eq!(channel_position_m("a_2.01m"), Some(2.01));
        assert_eq!(channel_position_m("acc_left_0.5m"), Some(0.5));
        assert_eq!(channel_position_m("midspan_m"), None);
        assert_eq!(channel_position_m("a_2.01"), None);
        assert_eq!(channel_position_m("a_-1m"), None);
        assert_eq!(channel_position_m("a_infm"), None);
    }
}
