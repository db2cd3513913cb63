//! The per-point field of a sweep as CSV: header
//! `position,mass_ratio,freq_ratio,damping_ratio,lambda2,objective,status,zeta_0,freq_0,…`
//! (TMD) or `position,viscous_coef,lambda2,objective,status,zeta_0,freq_0,…` (viscous), with
//! index 0 the damper mode, empty where the device has none.

use super::backend::FieldPoint;
use super::job::SweepJob;
use super::point::{STATUS_FAILED, STATUS_MISSING, STATUS_OK};
use crate::model::ClosedKind;
use std::io::Write;

/// The CSV header line (without newline).
pub fn header(device: ClosedKind, modes: usize) -> String {
    let mut h = String::from(match device {
        ClosedKind::Tmd => "position,mass_ratio,freq_ratio,damping_ratio,lambda2,objective,status",
        ClosedKind::Viscous => "position,viscous_coef,lambda2,objective,status",
    });
    for k in 0..=modes {
        h.push_str(&format!(",zeta_{k},freq_{k}"));
    }
    h
}

/// The status column: `ok`, `failed-mode-K` (K = 0 the damper seed) or `missing-modes`.
pub fn status_text(status: u32) -> String {
    match status {
        STATUS_OK => "ok".into(),
        STATUS_MISSING => "missing-modes".into(),
        s => format!("failed-mode-{}", s - STATUS_FAILED),
    }
}

/// A finite number in the one format of the project's messages and CSVs
/// ([`crate::case::rules::show`]: exact, in scientific notation when very small or large);
/// nothing for a missing value.
fn number(out: &mut String, x: f64) {
    if x.is_finite() {
        out.push_str(&crate::case::rules::show(x));
    }
}

/// Writes the rows of points `start..start + rows.len()`.
pub fn write_rows(
    out: &mut dyn Write,
    job: &SweepJob,
    start: u64,
    rows: &[FieldPoint],
) -> std::io::Result<()> {
    let mut line = String::with_capacity(512);
    for (offset, row) in rows.iter().enumerate() {
        line.clear();
        let v = job.values(&job.digits(start + offset as u64));
        let columns: &[usize] = match job.grid.device {
            ClosedKind::Tmd => &[1, 2, 3, 4, 0],
            ClosedKind::Viscous => &[1, 4, 0],
        };
        for &slot in columns {
            number(&mut line, v[slot]);
            line.push(',');
        }
        number(&mut line, row.objective);
        line.push(',');
        line.push_str(&status_text(row.status));
        for k in 0..=job.modes {
            line.push(',');
            number(&mut line, row.zeta[k]);
            line.push(',');
            number(&mut line, row.freq[k]);
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    Ok(())
}
