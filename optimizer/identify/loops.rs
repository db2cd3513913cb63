//! A damper's test loops as `identify mr` reads them (docs/model.md §14): a CSV with
//! `time_s`, `displacement_m`, `force_n`, optionally `velocity_m_s` and `current_a`. One file
//! may hold several records: a new one starts where the current changes or the time starts
//! again. Each record is sampled uniformly, moves, and holds at least one full cycle.

use super::record::{Table, read_table, uniform_rate};
use crate::model::limits;
use std::f64::consts::PI;

/// One test record at one coil current.
#[derive(Clone, Debug, PartialEq)]
pub struct TestRecord {
    /// Where it is: "FILE rows A–B".
    pub label: String,
    /// The coil current, A.
    pub current_a: f64,
    /// Times, s (uniform).
    pub time_s: Vec<f64>,
    /// The stroke, m.
    pub displacement_m: Vec<f64>,
    /// The stroke's velocity, m/s (measured, or [`differentiate`]d).
    pub velocity_m_s: Vec<f64>,
    /// The force, N.
    pub force_n: Vec<f64>,
    /// Whether the velocity was measured (else differentiated, [`VelocityFilter`]).
    pub velocity_measured: bool,
    /// The loop's fundamental frequency, Hz (full cycles over their duration).
    pub frequency_hz: f64,
    /// Half the stroke's range, m.
    pub amplitude_m: f64,
    /// The samples of the whole cycles: from the first upward crossing of the stroke's mid
    /// level to the last (their count is `cycles`).
    pub whole_cycles: std::ops::Range<usize>,
    /// How many whole cycles.
    pub cycles: usize,
}

/// How a velocity is obtained from a displacement record that has none: a second-order
/// Butterworth low-pass run forward and backward (zero phase, fourth order in magnitude)
/// at `cutoff_hz`, then central differences.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct VelocityFilter {
    /// The low-pass's corner, Hz.
    pub cutoff_hz: f64,
}

/// The default corner: 20 times the loop's frequency, at most 0.2 of the sampling rate.
pub fn default_cutoff_hz(frequency_hz: f64, sample_hz: f64) -> f64 {
    (20.0 * frequency_hz).min(0.2 * sample_hz)
}

/// Most records one file may hold.
pub const MAX_RECORDS: usize = 200;

/// The stroke must span more than this, m (a record "without motion" is refused).
const MIN_STROKE_M: f64 = 1e-7;

/// Reads the test records of one file. `name` labels them; `current_a` is the current of a
/// file without a `current_a` column (refused beside one); `cutoff_hz` the differentiating
/// filter's corner where the file has no velocity (default [`default_cutoff_hz`]).
pub fn read_test_records(
    text: &str,
    name: &str,
    current_a: Option<f64>,
    cutoff_hz: Option<f64>,
) -> Result<Vec<TestRecord>, String> {
    let table = read_table(text)?;
    let col = |n: &str| table.column(n);
    let (Some(t), Some(x), Some(f)) = (col("time_s"), col("displacement_m"), col("force_n")) else {
        return Err(format!(
            "row 1: the columns are {}; a test record needs time_s, displacement_m and force_n (velocity_m_s and current_a optional)",
            table.names.join(", ")
        ));
    };
    let known = [
        "time_s",
        "displacement_m",
        "force_n",
        "velocity_m_s",
        "current_a",
    ];
    if let Some((k, other)) = table
        .names
        .iter()
        .enumerate()
        .find(|(_, n)| !known.contains(&n.as_str()))
    {
        return Err(format!(
            "row 1, column {}: `{}` is not a test column (time_s, displacement_m, force_n, velocity_m_s, current_a)",
            k + 1,
            crate::case::rules::printable(other)
        ));
    }
    let v = col("velocity_m_s");
    let i = col("current_a");
    if i.is_some() && current_a.is_some() {
        return Err("--current-a: the file has a current_a column; leave it out".into());
    }
    if let Some(i) = i
        && let Some(k) = table.columns[i].iter().position(|&a| a < 0.0)
    {
        return Err(format!(
            "row {}, column {} (current_a): {} A is negative",
            table.file_rows[k],
            i + 1,
            table.columns[i][k]
        ));
    }
    let spans = split(&table, t, i);
    if spans.len() > MAX_RECORDS {
        return Err(format!(
            "{} records: a file holds at most {MAX_RECORDS}",
            spans.len()
        ));
    }
    spans
        .into_iter()
        .map(|span| {
            let rows = (table.file_rows[span.start], table.file_rows[span.end - 1]);
            let label = format!("{name} rows {}–{}", rows.0, rows.1);
            let current = i.map_or(current_a.unwrap_or(0.0), |i| table.columns[i][span.start]);
            let part = |c: usize| table.columns[c][span.clone()].to_vec();
            record(
                label,
                current,
                part(t),
                part(x),
                v.map(part),
                part(f),
                span.start,
                cutoff_hz,
            )
        })
        .collect()
}

/// The data rows of each record: a new one where the current changes or the time does not
/// increase.
fn split(table: &Table, t: usize, i: Option<usize>) -> Vec<std::ops::Range<usize>> {
    let times = &table.columns[t];
    let mut spans = Vec::new();
    let mut start = 0;
    for k in 1..table.rows() {
        let current_changes = i.is_some_and(|i| table.columns[i][k] != table.columns[i][k - 1]);
        if current_changes || times[k] <= times[k - 1] {
            spans.push(start..k);
            start = k;
        }
    }
    if table.rows() > 0 {
        spans.push(start..table.rows());
    }
    spans
}

#[allow(clippy::too_many_arguments)]
fn record(
    label: String,
    current_a: f64,
    time_s: Vec<f64>,
    displacement_m: Vec<f64>,
    velocity: Option<Vec<f64>>,
    force_n: Vec<f64>,
    first_row: usize,
    cutoff_hz: Option<f64>,
) -> Result<TestRecord, String> {
    if time_s.len() < 8 {
        return Err(format!(
            "{label}: {} samples: a record needs many per cycle",
            time_s.len()
        ));
    }
    let sample_hz = uniform_rate(&time_s, first_row).map_err(|e| format!("{label}: {e}"))?;
    for (name, values, limit) in [
        ("displacement_m", &displacement_m, limits::MAX_STROKE_M.max),
        ("force_n", &force_n, limits::MAX_FORCE_N.max),
    ] {
        if let Some(k) = values.iter().position(|v| v.abs() > limit) {
            return Err(format!(
                "{label}: row {} ({name}): {} is beyond ±{limit:e}, not a damper test",
                first_row + k + 2,
                values[k]
            ));
        }
    }
    let (lo, hi) = displacement_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if hi - lo <= MIN_STROKE_M {
        return Err(format!(
            "{label}: the stroke spans {:.3e} m: the damper does not move",
            hi - lo
        ));
    }
    let mean_force = force_n.iter().sum::<f64>() / force_n.len() as f64;
    if force_n
        .iter()
        .all(|f| (f - mean_force).abs() <= 1e-12 * mean_force.abs().max(1e-9))
    {
        return Err(format!(
            "{label}: the force is constant ({mean_force} N): the damper does not resist, nothing to fit"
        ));
    }
    let mid = 0.5 * (lo + hi);
    let ups: Vec<usize> = (1..displacement_m.len())
        .filter(|&k| displacement_m[k - 1] < mid && displacement_m[k] >= mid)
        .collect();
    if ups.len() < 2 {
        return Err(format!(
            "{label}: no full cycle (the stroke crosses its mid level upward {} time(s)): a loop needs at least one whole cycle",
            ups.len()
        ));
    }
    let (first, last) = (ups[0], ups[ups.len() - 1]);
    let cycles = ups.len() - 1;
    let frequency_hz = cycles as f64 / (time_s[last] - time_s[first]);
    let (velocity_m_s, velocity_measured) = match velocity {
        Some(v) => (v, true),
        None => {
            let cutoff = cutoff_hz.unwrap_or_else(|| default_cutoff_hz(frequency_hz, sample_hz));
            if !(cutoff > 0.0 && cutoff < 0.5 * sample_hz) {
                return Err(format!(
                    "--velocity-cutoff-hz: {cutoff} Hz must lie in (0, {}) Hz, below half the sampling rate",
                    0.5 * sample_hz
                ));
            }
            (
                differentiate(
                    &displacement_m,
                    sample_hz,
                    VelocityFilter { cutoff_hz: cutoff },
                ),
                false,
            )
        }
    };
    Ok(TestRecord {
        label,
        current_a,
        time_s,
        displacement_m,
        velocity_m_s,
        force_n,
        velocity_measured,
        frequency_hz,
        amplitude_m: 0.5 * (hi - lo),
        whole_cycles: first..last + 1,
        cycles,
    })
}

/// The velocity of a uniformly sampled displacement through `filter`.
pub fn differentiate(x: &[f64], sample_hz: f64, filter: VelocityFilter) -> Vec<f64> {
    let smooth = low_pass_zero_phase(x, filter.cutoff_hz, sample_hz);
    let n = smooth.len();
    let dt = 1.0 / sample_hz;
    (0..n)
        .map(|k| match k {
            0 => (smooth[1] - smooth[0]) / dt,
            k if k == n - 1 => (smooth[n - 1] - smooth[n - 2]) / dt,
            k => (smooth[k + 1] - smooth[k - 1]) / (2.0 * dt),
        })
        .collect()
}

/// A second-order Butterworth low-pass (the bilinear transform, prewarped) forward and
/// backward, the ends padded by odd reflection so that they do not ring.
fn low_pass_zero_phase(x: &[f64], cutoff_hz: f64, sample_hz: f64) -> Vec<f64> {
    let k = (PI * cutoff_hz / sample_hz).tan();
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let norm = 1.0 / (1.0 + k / q + k * k);
    let b0 = k * k * norm;
    let (b1, b2) = (2.0 * b0, b0);
    let a1 = 2.0 * (k * k - 1.0) * norm;
    let a2 = (1.0 - k / q + k * k) * norm;
    let n = x.len();
    let pad = (3.0 * sample_hz / cutoff_hz).ceil().min((n - 1) as f64) as usize;
    let mut padded = Vec::with_capacity(n + 2 * pad);
    padded.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
    padded.extend_from_slice(x);
    padded.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
    let run = |s: &mut Vec<f64>| {
        let (mut x1, mut x2, mut y1, mut y2) = (s[0], s[0], s[0], s[0]);
        for v in s.iter_mut() {
            let x0 = *v;
            let y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            *v = y0;
        }
    };
    run(&mut padded);
    padded.reverse();
    run(&mut padded);
    padded.reverse();
    padded[pad..pad + n].to_vec()
}

/// ∮F dx over a record's whole cycles divided by their count (trapezoidal), J per cycle.
pub fn energy_per_cycle(r: &TestRecord, force: &[f64]) -> f64 {
    let span = r.whole_cycles.clone();
    let x = &r.displacement_m;
    let sum: f64 = (span.start..span.end - 1)
        .map(|k| 0.5 * (force[k] + force[k + 1]) * (x[k + 1] - x[k]))
        .sum();
    sum / r.cycles as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine_file(current: Option<f64>, f_hz: f64, cycles: f64, per_s: f64, with_v: bool) -> String {
        let mut s = String::from("time_s,displacement_m,force_n");
        if with_v {
            s.push_str(",velocity_m_s");
        }
        if current.is_some() {
            s.push_str(",current_a");
        }
        s.push('\n');
        // A quarter period past the last cycle: its end is a crossing inside the record.
        let n = ((cycles + 0.25) / f_hz * per_s) as usize;
        for k in 0..=n {
            let t = k as f64 / per_s;
            let w = 2.0 * PI * f_hz;
            let x = 0.01 * (w * t).sin();
            s.push_str(&format!("{t},{x},{}", 50.0 * (w * t).cos()));
            if with_v {
                s.push_str(&format!(",{}", 0.01 * w * (w * t).cos()));
            }
            if let Some(i) = current {
                s.push_str(&format!(",{i}"));
            }
            s.push('\n');
        }
        s
    }

    #[test]
    fn records_split_at_a_new_current_or_a_new_time_and_differentiate_a_sine() {
        let a = sine_file(Some(0.0), 2.0, 3.0, 500.0, false);
        let b = sine_file(Some(0.5), 1.0, 4.0, 500.0, false);
        let text = format!("{a}{}", b.lines().skip(1).collect::<Vec<_>>().join("\n"));
        let records = read_test_records(&text, "t.csv", None, None).unwrap();
        assert_eq!(records.len(), 2);
        assert_eq!(records[1].current_a, 0.5);
        assert_eq!(records[0].cycles, 2);
        assert!((records[1].frequency_hz - 1.0).abs() < 1e-3);
        assert!((records[0].amplitude_m - 0.01).abs() < 1e-6);
        // The differentiated velocity against the exact one, away from the ends.
        let r = &records[1];
        let w = 2.0 * PI;
        let worst = (50..r.time_s.len() - 50)
            .map(|k| (r.velocity_m_s[k] - 0.01 * w * (w * r.time_s[k]).cos()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-3 * 0.01 * w, "{worst}");
        // Two files of one current, a time reset between them.
        let c = sine_file(None, 1.0, 2.5, 200.0, true);
        let text = format!("{c}{}", c.lines().skip(1).collect::<Vec<_>>().join("\n"));
        let records = read_test_records(&text, "u.csv", Some(0.2), None).unwrap();
        assert_eq!(records.len(), 2);
        assert!(records[0].velocity_measured && records[1].current_a == 0.2);
    }

    #[test]
    fn bad_records_are_refused_with_the_reason() {
        let refused = |text: &str, current: Option<f64>, want: &str| {
            let e = read_test_records(text, "t.csv", current, None).unwrap_err();
            assert!(e.contains(want), "{want}: {e}");
        };
        refused(
            "time_s,force_n\n0,1\n",
            None,
            "needs time_s, displacement_m",
        );
        refused(
            "time_s,displacement_m,force_n,temp\n0,0,0,1\n",
            None,
            "`temp` is not a test column",
        );
        let still = (0..100)
            .map(|k| format!("{},0.001,3\n", k as f64 * 0.01))
            .collect::<String>();
        refused(
            &format!("time_s,displacement_m,force_n\n{still}"),
            None,
            "does not move",
        );
        let half = sine_file(None, 1.0, 0.8, 200.0, false);
        refused(&half, None, "no full cycle");
        let loud =
            sine_file(None, 1.0, 2.0, 100.0, false).replacen("\n0,0,50\n", "\n0,0,5e12\n", 1);
        refused(&loud, None, "beyond");
        let flat = sine_file(None, 1.0, 2.0, 100.0, false)
            .lines()
            .enumerate()
            .map(|(k, l)| {
                if k == 0 {
                    l.to_string()
                } else {
                    let c: Vec<&str> = l.split(',').collect();
                    format!("{},{},5", c[0], c[1])
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        refused(&flat, None, "the force is constant");
        let with_current = sine_file(Some(0.1), 1.0, 2.0, 200.0, false);
        refused(&with_current, Some(0.3), "--current-a");
        let negative = with_current.replace(",0.1\n", ",-0.1\n");
        refused(&negative, None, "is negative");
        let gap = sine_file(None, 1.0, 3.0, 100.0, false).replacen("\n0.05,", "\n0.055,", 1);
        refused(&gap, None, "the sampling must be uniform");
    }
}
