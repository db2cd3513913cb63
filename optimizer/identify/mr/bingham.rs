//! Bingham's model fitted per current (docs/model.md §14): on the sliding parts of the loops
//! (|u̇| above a fraction of the record's peak velocity) F = C0·u̇ + F_y·sgn(u̇) + F0 is
//! linear in C0, F_y and one offset F0 per record, solved by least squares.

use crate::identify::loops::TestRecord;
use nalgebra::{DMatrix, DVector};

/// C0 and F_y at one current with their standard errors, and each record's offset.
#[derive(Clone, Debug, PartialEq)]
pub struct BinghamFit {
    /// C0, N·s/m.
    pub c0: f64,
    /// F_y, N.
    pub yield_force: f64,
    /// Standard errors of (C0, F_y) from the residual, the samples taken independent.
    pub std: (f64, f64),
    /// F0 of each record, N.
    pub offsets: Vec<f64>,
}

/// The fit over `records` (one current), sliding where |u̇| > `sliding_above`·max|u̇|.
/// Err where the sliding samples do not determine C0 and F_y.
pub fn fit(records: &[&TestRecord], sliding_above: f64) -> Result<BinghamFit, String> {
    let k = records.len();
    let mut rows: Vec<(usize, f64, f64, f64)> = Vec::new();
    for (r_index, r) in records.iter().enumerate() {
        let peak = r.velocity_m_s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for ((&v, &f), _) in r.velocity_m_s.iter().zip(&r.force_n).zip(0..) {
            if v.abs() > sliding_above * peak {
                rows.push((r_index, v, v.signum(), f));
            }
        }
    }
    let unknowns = 2 + k;
    if rows.len() < 2 * unknowns {
        return Err(format!(
            "{} sliding samples (|u̇| above {} of the peak) for {unknowns} unknowns",
            rows.len(),
            sliding_above
        ));
    }
    let a = DMatrix::from_fn(rows.len(), unknowns, |i, c| {
        let (rec, v, s, _) = rows[i];
        match c {
            0 => v,
            1 => s,
            c => f64::from(u8::from(c - 2 == rec)),
        }
    });
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.3));
    let ata = a.transpose() * &a;
    let Some(inv) = ata.clone().try_inverse() else {
        return Err("the sliding samples do not separate C0 from F_y (one velocity only?)".into());
    };
    let x = &inv * (a.transpose() * &b);
    let residual = &a * &x - &b;
    let dof = (rows.len() - unknowns).max(1) as f64;
    let sigma2 = residual.norm_squared() / dof;
    Ok(BinghamFit {
        c0: x[0],
        yield_force: x[1],
        std: ((sigma2 * inv[(0, 0)]).sqrt(), (sigma2 * inv[(1, 1)]).sqrt()),
        offsets: x.iter().skip(2).copied().collect(),
    })
}

/// Bingham's force along a record: C0·u̇ + F_y·sgn(u̇) + offset.
pub fn force(r: &TestRecord, c0: f64, yield_force: f64, offset: f64) -> Vec<f64> {
    r.velocity_m_s
        .iter()
        .map(|&v| {
            let s = if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            };
            c0 * v + yield_force * s + offset
        })
        .collect()
}
