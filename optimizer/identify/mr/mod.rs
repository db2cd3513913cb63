//! An MR damper characterised from its test loops (docs/model.md §14): Bingham's C0 and F_y
//! per current by linear least squares ([`bingham`]), or Spencer's Bouc–Wen model over every
//! record by nonlinear least squares on the force history ([`bouc_wen`]); then the law in the
//! current (the table as measured, or affine), the fit's quality per record (nrmse and the
//! energy per cycle), the prediction of held-out records, and the case's `[mr]` section.

pub mod bingham;
pub mod bouc_wen;
pub mod lm;
pub mod synthetic;

use super::loops::{TestRecord, energy_per_cycle};
use crate::model::mr::{BoucWenParams, Coefficients, CurrentLaw, MrModel, SPENCER_1997};
use serde::Serialize;

/// Which model is fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FitModel {
    /// F = C0·u̇ + F_y·sgn(u̇).
    Bingham,
    /// Spencer et al. (1997).
    BoucWen,
}

/// How the per-current values become a law in the current.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LawForm {
    /// The values as measured, interpolated linearly between the currents.
    Table,
    /// A least-squares line in the current through them.
    Affine,
}

/// What `identify mr` is asked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitRequest {
    /// The model.
    pub model: FitModel,
    /// The law's form.
    pub law: LawForm,
    /// Bingham: the sliding samples, |u̇| above this fraction of the record's peak velocity.
    pub sliding_above: f64,
}

/// Default sliding threshold, a fraction of the peak velocity.
pub const SLIDING_ABOVE: f64 = 0.2;

/// One record against the model.
#[derive(Clone, Debug, Serialize)]
pub struct RecordQuality {
    /// Where it is.
    pub record: String,
    /// A.
    pub current_a: f64,
    /// The loop's frequency, Hz.
    pub frequency_hz: f64,
    /// Half the stroke's range, m.
    pub amplitude_m: f64,
    /// Whole cycles.
    pub cycles: usize,
    /// RMS(model − measured)/RMS(measured) over the compared samples, a fraction.
    pub nrmse: f64,
    /// Energy dissipated per cycle, measured / model.
    pub energy_ratio: f64,
    /// The constant force taken out (the rig's preload, k1·x0), N.
    pub offset_n: f64,
    /// "measured" or "differentiated".
    pub velocity: &'static str,
    /// The model's force at every sample (for the loops' plots).
    #[serde(skip)]
    pub model_force_n: Vec<f64>,
}

/// The model at one current.
#[derive(Clone, Debug, Serialize)]
pub struct CurrentFit {
    /// A.
    pub current_a: f64,
    /// The parameters at this current (for Bouc–Wen, k0…n are shared by every current).
    pub parameters: serde_json::Map<String, serde_json::Value>,
    /// Their standard errors, null where the loops do not determine one.
    pub parameter_std: serde_json::Map<String, serde_json::Value>,
    /// RMS of its records' nrmse.
    pub nrmse: f64,
    /// Energy per cycle over its records, measured / model.
    pub energy_ratio: f64,
    /// Each record.
    pub records: Vec<RecordQuality>,
}

/// The fitted element.
#[derive(Clone, Debug, Serialize)]
pub struct MrFit {
    /// The model.
    pub model: FitModel,
    /// Per current, increasing.
    pub currents: Vec<CurrentFit>,
    /// The law in the current: its form and values.
    pub law: serde_json::Value,
    /// The motion the records span: the model is fitted there and extrapolates beyond.
    pub range: Range,
    /// The held-out records predicted by the law.
    pub holdout: Vec<RecordQuality>,
    /// What the user should know.
    pub warnings: Vec<String>,
    /// Bouc–Wen: the iterations of the last descent, and the starts tried.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub search: Option<serde_json::Value>,
    /// The element over its current, as a case's `[mr]` holds it.
    #[serde(skip)]
    pub element: MrModel,
}

/// The motion a set of records spans.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Range {
    /// The largest |u̇|, m/s.
    pub max_velocity_m_s: f64,
    /// The largest stroke amplitude, m.
    pub max_stroke_m: f64,
    /// The smallest stroke amplitude, m.
    pub min_stroke_m: f64,
    /// The loops' frequencies, lowest and highest, Hz.
    pub frequency_hz: [f64; 2],
}

impl Range {
    fn of(records: &[TestRecord]) -> Self {
        let fold = |f: fn(&TestRecord) -> f64, init: f64, pick: fn(f64, f64) -> f64| {
            records.iter().map(f).fold(init, pick)
        };
        Self {
            max_velocity_m_s: records
                .iter()
                .flat_map(|r| r.velocity_m_s.iter())
                .fold(0.0f64, |m, v| m.max(v.abs())),
            max_stroke_m: fold(|r| r.amplitude_m, 0.0, f64::max),
            min_stroke_m: fold(|r| r.amplitude_m, f64::INFINITY, f64::min),
            frequency_hz: [
                fold(|r| r.frequency_hz, f64::INFINITY, f64::min),
                fold(|r| r.frequency_hz, 0.0, f64::max),
            ],
        }
    }
}

/// The records' currents, distinct and increasing, and each record's index into them.
fn groups(records: &[TestRecord]) -> (Vec<f64>, Vec<usize>) {
    let mut currents: Vec<f64> = records.iter().map(|r| r.current_a).collect();
    currents.sort_by(f64::total_cmp);
    currents.dedup();
    let index = records
        .iter()
        .map(|r| {
            currents
                .iter()
                .position(|&c| c == r.current_a)
                .expect("listed")
        })
        .collect();
    (currents, index)
}

/// The records of current `g` (`group[i]`: record i's current index).
fn of_current<'a>(records: &'a [TestRecord], group: &[usize], g: usize) -> Vec<&'a TestRecord> {
    records
        .iter()
        .zip(group)
        .filter(|(_, k)| **k == g)
        .map(|(r, _)| r)
        .collect()
}

/// Fits `request.model` to `records` and predicts `holdout` with it.
pub fn fit(
    records: &[TestRecord],
    holdout: &[TestRecord],
    request: &FitRequest,
) -> Result<MrFit, String> {
    if records.is_empty() {
        return Err("no record to fit".into());
    }
    let (currents, group) = groups(records);
    if currents.len() > crate::model::mr::MAX_BOUC_WEN_ROWS {
        return Err(format!(
            "{} currents: a fit takes at most {}",
            currents.len(),
            crate::model::mr::MAX_BOUC_WEN_ROWS
        ));
    }
    let mut warnings = Vec::new();
    if records.iter().any(|r| !r.velocity_measured) {
        warnings.push(
            "velocity differentiated from the displacement (a zero-phase Butterworth low-pass, then central differences; docs/model.md §14)".into(),
        );
    }
    let mut out = match request.model {
        FitModel::Bingham => fit_bingham(records, &currents, &group, request)?,
        FitModel::BoucWen => fit_bouc_wen(records, &currents, &group, request)?,
    };
    out.warnings.splice(0..0, warnings);
    out.range = Range::of(records);
    out.warnings.push(format!(
        "the model is fitted to peak velocities up to {:.3} m/s and strokes of {:.3}–{:.3} mm at {:.3}–{:.3} Hz; where it is used beyond (a cable mode's stroke and frequency), it extrapolates",
        out.range.max_velocity_m_s,
        1e3 * out.range.min_stroke_m,
        1e3 * out.range.max_stroke_m,
        out.range.frequency_hz[0],
        out.range.frequency_hz[1]
    ));
    for r in holdout {
        let v = r.velocity_m_s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if v > 1.05 * out.range.max_velocity_m_s || r.amplitude_m > 1.05 * out.range.max_stroke_m {
            out.warnings.push(format!(
                "{}: held out beyond the fitted motion ({v:.3} m/s, {:.2} mm): its prediction is an extrapolation",
                r.label,
                1e3 * r.amplitude_m
            ));
        }
    }
    if request.law == LawForm::Affine && currents.len() > 2 {
        out.warnings.push(format!(
            "the affine law passes near, not through, the {} currents' values: compare law.worst_relative_deviation",
            currents.len()
        ));
    }
    out.holdout = holdout
        .iter()
        .map(|r| predict(&out.element, request.model, r))
        .collect();
    if request.model == FitModel::BoucWen {
        for r in records.iter().filter(|r| r.cycles < 2) {
            out.warnings.push(format!(
                "{}: one whole cycle: the model's start from rest is compared too",
                r.label
            ));
        }
    }
    Ok(out)
}

/// The force a fitted element predicts along `r` from rest, and its quality (the offset
/// its own mean residual).
fn predict(element: &MrModel, model: FitModel, r: &TestRecord) -> RecordQuality {
    let force = match (model, element.at(r.current_a)) {
        (FitModel::Bingham, crate::model::mr::MrElement::Bingham { c0, yield_force }) => {
            bingham::force(r, c0, yield_force, 0.0)
        }
        (_, crate::model::mr::MrElement::BoucWen { params, command_v }) => {
            bouc_wen_element(&params, command_v).force(r, None).0
        }
        _ => unreachable!("a fit's element is its model's"),
    };
    let span = if model == FitModel::BoucWen {
        bouc_wen::fitted_span(r)
    } else {
        0..r.time_s.len()
    };
    quality(r, force, span)
}

/// The Bouc–Wen element at a settled command in the fit's form (A = 1).
fn bouc_wen_element(p: &BoucWenParams, command: f64) -> bouc_wen::Element {
    let at = p.coefficients.at(command);
    // A ≠ 1: z' = z/A gives the same force with α' = αA, γ' = γA^{n−1}, β' = βA^{n−1}.
    let s = p.a;
    bouc_wen::Element {
        alpha: at.alpha * s,
        c0: at.c0,
        c1: at.c1,
        k0: p.k0,
        k1: p.k1,
        gamma: p.gamma * s.powf(p.n - 1.0),
        beta: p.beta * s.powf(p.n - 1.0),
        n: p.n,
    }
}

/// nrmse and the energy ratio of `force` (offset taken out over `span`) against `r`.
fn quality(r: &TestRecord, mut force: Vec<f64>, span: std::ops::Range<usize>) -> RecordQuality {
    let n = span.len() as f64;
    let offset = span.clone().map(|k| r.force_n[k] - force[k]).sum::<f64>() / n;
    for f in &mut force {
        *f += offset;
    }
    let mean = span.clone().map(|k| r.force_n[k]).sum::<f64>() / n;
    let rms = (span
        .clone()
        .map(|k| (r.force_n[k] - mean).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let err = (span
        .clone()
        .map(|k| (force[k] - r.force_n[k]).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    RecordQuality {
        record: r.label.clone(),
        current_a: r.current_a,
        frequency_hz: r.frequency_hz,
        amplitude_m: r.amplitude_m,
        cycles: r.cycles,
        nrmse: err / rms.max(f64::MIN_POSITIVE),
        energy_ratio: energy_per_cycle(r, &r.force_n) / energy_per_cycle(r, &force),
        offset_n: offset,
        velocity: if r.velocity_measured {
            "measured"
        } else {
            "differentiated"
        },
        model_force_n: force,
    }
}

/// Pools a current's records: RMS of nrmse, energy ratio of the sums.
fn current_fit(
    current_a: f64,
    parameters: serde_json::Map<String, serde_json::Value>,
    parameter_std: serde_json::Map<String, serde_json::Value>,
    records: Vec<RecordQuality>,
    measured: &[&TestRecord],
) -> CurrentFit {
    let nrmse =
        (records.iter().map(|q| q.nrmse * q.nrmse).sum::<f64>() / records.len() as f64).sqrt();
    let (e_meas, e_model) = records
        .iter()
        .zip(measured)
        .fold((0.0, 0.0), |(a, b), (q, r)| {
            (
                a + energy_per_cycle(r, &r.force_n),
                b + energy_per_cycle(r, &q.model_force_n),
            )
        });
    CurrentFit {
        current_a,
        parameters,
        parameter_std,
        nrmse,
        energy_ratio: e_meas / e_model,
        records,
    }
}

fn number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

fn map(pairs: &[(&str, Option<f64>)]) -> serde_json::Map<String, serde_json::Value> {
    pairs
        .iter()
        .map(|(k, v)| ((*k).to_string(), v.map_or(serde_json::Value::Null, number)))
        .collect()
}

/// A least-squares line v = a + b·I through (I, v); (v, 0) for one current.
fn line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    if points.len() < 2 {
        return (points[0].1, 0.0);
    }
    let (mi, mv) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let sxx: f64 = points.iter().map(|p| (p.0 - mi).powi(2)).sum();
    let sxv: f64 = points.iter().map(|p| (p.0 - mi) * (p.1 - mv)).sum();
    let b = sxv / sxx;
    (mv - b * mi, b)
}

/// The worst |line − value|/max|value| over the points.
fn deviation(points: &[(f64, f64)], (a, b): (f64, f64)) -> f64 {
    let top = points.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
    points
        .iter()
        .map(|p| (a + b * p.0 - p.1).abs() / top.max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max)
}

fn fit_bingham(
    records: &[TestRecord],
    currents: &[f64],
    group: &[usize],
    request: &FitRequest,
) -> Result<MrFit, String> {
    let mut fits = Vec::new();
    let mut per_current = Vec::new();
    let mut warnings = Vec::new();
    for (g, &current) in currents.iter().enumerate() {
        let mine = of_current(records, group, g);
        let f =
            bingham::fit(&mine, request.sliding_above).map_err(|e| format!("{current} A: {e}"))?;
        if f.c0 < 0.0 || f.yield_force < 0.0 {
            warnings.push(format!(
                "{current} A: C0 = {:.4e} N·s/m, F_y = {:.4e} N: a negative value is held at 0 in the law (the loops are not a Bingham element's)",
                f.c0, f.yield_force
            ));
        }
        let qualities: Vec<RecordQuality> = mine
            .iter()
            .zip(&f.offsets)
            .map(|(r, &o)| {
                quality(
                    r,
                    bingham::force(r, f.c0, f.yield_force, o),
                    0..r.time_s.len(),
                )
            })
            .collect();
        fits.push(current_fit(
            current,
            map(&[
                ("c0_n_s_per_m", Some(f.c0)),
                ("yield_force_n", Some(f.yield_force)),
            ]),
            map(&[
                ("c0_n_s_per_m", Some(f.std.0)),
                ("yield_force_n", Some(f.std.1)),
            ]),
            qualities,
            &mine,
        ));
        per_current.push((current, f.c0.max(0.0), f.yield_force.max(0.0)));
    }
    let c0: Vec<(f64, f64)> = per_current.iter().map(|p| (p.0, p.1)).collect();
    let fy: Vec<(f64, f64)> = per_current.iter().map(|p| (p.0, p.2)).collect();
    let (element, law) = if request.law == LawForm::Table && currents.len() >= 2 {
        (
            MrModel::Bingham {
                c0: CurrentLaw::Table(c0.clone()),
                yield_force: CurrentLaw::Table(fy.clone()),
            },
            serde_json::json!({
                "form": "table",
                "current_a": currents,
                "c0_n_s_per_m": c0.iter().map(|p| p.1).collect::<Vec<_>>(),
                "yield_force_n": fy.iter().map(|p| p.1).collect::<Vec<_>>(),
            }),
        )
    } else {
        let (lc, lf) = (line(&c0), line(&fy));
        let law = |(a, b): (f64, f64)| {
            if b == 0.0 {
                CurrentLaw::Fixed(a)
            } else {
                CurrentLaw::Affine {
                    at_zero: a,
                    per_a: b,
                }
            }
        };
        (
            MrModel::Bingham {
                c0: law(lc),
                yield_force: law(lf),
            },
            serde_json::json!({
                "form": "affine",
                "c0_n_s_per_m": lc.0,
                "c0_n_s_per_m_per_a": lc.1,
                "yield_force_n": lf.0,
                "yield_force_n_per_a": lf.1,
                "worst_relative_deviation": deviation(&c0, lc).max(deviation(&fy, lf)),
            }),
        )
    };
    Ok(MrFit {
        model: FitModel::Bingham,
        currents: fits,
        law,
        range: Range::of(records),
        holdout: Vec::new(),
        warnings,
        search: None,
        element,
    })
}

/// The starts of the Bouc–Wen fit, from each current's Bingham fit on the same loops:
/// α·z_max = F_y, c0 = C0, c1 a multiple of it, z_max a fraction of the strokes.
/// Also each current's F_y.
fn starts(
    records: &[TestRecord],
    currents: &[f64],
    group: &[usize],
) -> Result<(Vec<Vec<f64>>, Vec<f64>), String> {
    let stroke = records
        .iter()
        .map(|r| r.amplitude_m)
        .fold(f64::INFINITY, f64::min);
    let mut own = Vec::new();
    let mut force_scale: f64 = 0.0;
    for (g, current) in currents.iter().enumerate() {
        let mine = of_current(records, group, g);
        let b = bingham::fit(&mine, SLIDING_ABOVE).map_err(|e| format!("{current} A: {e}"))?;
        let peak_v = mine
            .iter()
            .flat_map(|r| r.velocity_m_s.iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let fy = b.yield_force.max(1e-3 * b.c0.abs() * peak_v).max(1e-9);
        let c0 = b.c0.max(0.05 * fy / peak_v.max(1e-12)).max(1e-9);
        own.push((fy, c0));
        force_scale = force_scale.max(fy + c0 * peak_v);
    }
    let mut out = Vec::new();
    for (zmax_frac, c1_factor, rho) in [
        (0.01, 10.0, 0.5),
        (0.003, 10.0, 0.5),
        (0.03, 3.0, 0.0),
        (0.01, 30.0, 0.25),
    ] {
        let zmax = zmax_frac * stroke;
        let mut theta = vec![
            (0.1 * force_scale / stroke).ln(),
            (0.01 * force_scale / stroke).ln(),
            zmax.ln(),
            rho,
            2.0,
        ];
        for &(fy, c0) in &own {
            theta.extend([(fy / zmax).ln(), c0.ln(), (c1_factor * c0).ln()]);
        }
        out.push(theta);
    }
    Ok((out, own.iter().map(|o| o.0).collect()))
}

fn fit_bouc_wen(
    records: &[TestRecord],
    currents: &[f64],
    group: &[usize],
    request: &FitRequest,
) -> Result<MrFit, String> {
    use bouc_wen::{PER_CURRENT, SHARED};
    let refs: Vec<&TestRecord> = records.iter().collect();
    let problem = bouc_wen::Problem::new(&refs, group.to_vec(), currents.len());
    let (starts, yield_forces) = starts(records, currents, group)?;
    let best = bouc_wen::fit(&problem, &starts, &yield_forces)
        .ok_or("the Bouc–Wen model could not be evaluated from any start")?;
    let se = lm::standard_errors(&best);
    let theta = &best.theta;
    let shared = &theta[..SHARED];
    // Parameters' standard errors by the chain rule: log coordinates p·σ_θ.
    let log_std = |k: usize, value: f64| se[k].map(|s| s * value);
    let mut fits = Vec::new();
    let mut rows = Vec::new();
    let mut warnings = Vec::new();
    for (g, &current) in currents.iter().enumerate() {
        let own = &theta[SHARED + PER_CURRENT * g..SHARED + PER_CURRENT * (g + 1)];
        let e = bouc_wen::Element::from_theta(shared, own);
        let base = SHARED + PER_CURRENT * g;
        let parameters = map(&[
            ("alpha_n_per_m", Some(e.alpha)),
            ("c0_n_s_per_m", Some(e.c0)),
            ("c1_n_s_per_m", Some(e.c1)),
            ("k0_n_per_m", Some(e.k0)),
            ("k1_n_per_m", Some(e.k1)),
            ("gamma_per_m_n", Some(e.gamma)),
            ("beta_per_m_n", Some(e.beta)),
            ("a", Some(1.0)),
            ("n", Some(e.n)),
            ("yield_stroke_m", Some(e.zmax())),
            ("yield_force_n", Some(e.alpha * e.zmax())),
        ]);
        let std = map(&[
            ("alpha_n_per_m", log_std(base, e.alpha)),
            ("c0_n_s_per_m", log_std(base + 1, e.c0)),
            ("c1_n_s_per_m", log_std(base + 2, e.c1)),
            ("k0_n_per_m", log_std(0, e.k0)),
            ("k1_n_per_m", log_std(1, e.k1)),
            ("n", se[4]),
            ("yield_stroke_m", log_std(2, e.zmax())),
        ]);
        let mine: Vec<usize> = (0..records.len()).filter(|&i| group[i] == g).collect();
        let qualities: Vec<RecordQuality> = mine
            .iter()
            .map(|&i| {
                let r = &records[i];
                quality(r, e.force(r, None).0, bouc_wen::fitted_span(r))
            })
            .collect();
        let measured: Vec<&TestRecord> = mine.iter().map(|&i| &records[i]).collect();
        fits.push(current_fit(current, parameters, std, qualities, &measured));
        rows.push([current, e.alpha, e.c0, e.c1]);
    }
    if se.iter().any(Option::is_none) {
        warnings.push(
            "some parameters are not determined by these loops (their std is null): the model is not unique; judge it by the force fit and the held-out records".into(),
        );
    }
    let e0 = bouc_wen::Element::from_theta(shared, &theta[SHARED..SHARED + PER_CURRENT]);
    let (coefficients, max_command, law) = bouc_wen_law(&rows, request.law);
    let params = BoucWenParams {
        coefficients,
        k0: e0.k0,
        k1: e0.k1,
        gamma: e0.gamma,
        beta: e0.beta,
        a: 1.0,
        n: e0.n,
        filter_rate: SPENCER_1997.filter_rate,
        max_command_v: max_command,
        command_unit: "A",
    };
    warnings.push(format!(
        "the coil filter's rate is not identifiable from loops at constant currents: η = {} /s (Spencer's) is written",
        SPENCER_1997.filter_rate
    ));
    Ok(MrFit {
        model: FitModel::BoucWen,
        currents: fits,
        law,
        range: Range::of(records),
        holdout: Vec::new(),
        warnings,
        search: Some(serde_json::json!({
            "starts": starts.len(),
            "iterations": best.iterations,
            "sum_nrmse_squared": best.cost,
        })),
        element: MrModel::BoucWen {
            params,
            force_scale: 1.0,
            volts_per_a: 1.0,
        },
    })
}

/// The per-current rows (I, α, c0, c1) as a law: the table (or one row), or lines.
fn bouc_wen_law(rows: &[[f64; 4]], form: LawForm) -> (Coefficients, f64, serde_json::Value) {
    let top = rows[rows.len() - 1][0];
    let column = |k: usize| -> Vec<(f64, f64)> { rows.iter().map(|r| (r[0], r[k])).collect() };
    if form == LawForm::Table && rows.len() >= 2 {
        let law = serde_json::json!({
            "form": "table",
            "current_a": rows.iter().map(|r| r[0]).collect::<Vec<_>>(),
            "alpha_n_per_m": rows.iter().map(|r| r[1]).collect::<Vec<_>>(),
            "c0_n_s_per_m": rows.iter().map(|r| r[2]).collect::<Vec<_>>(),
            "c1_n_s_per_m": rows.iter().map(|r| r[3]).collect::<Vec<_>>(),
        });
        return (
            Coefficients::table(rows).expect("at most 16 currents"),
            top,
            law,
        );
    }
    let (a, c0, c1) = (line(&column(1)), line(&column(2)), line(&column(3)));
    let worst = deviation(&column(1), a)
        .max(deviation(&column(2), c0))
        .max(deviation(&column(3), c1));
    let law = serde_json::json!({
        "form": "affine",
        "alpha_n_per_m": a.0, "alpha_n_per_m_per_a": a.1,
        "c0_n_s_per_m": c0.0, "c0_n_s_per_m_per_a": c0.1,
        "c1_n_s_per_m": c1.0, "c1_n_s_per_m_per_a": c1.1,
        "max_current_a": top,
        "worst_relative_deviation": worst,
    });
    (Coefficients::Affine { alpha: a, c0, c1 }, top, law)
}

/// The `[mr]` section of a case that holds the fitted element at `currents_a`.
pub fn mr_section(fit: &MrFit, source: &str) -> String {
    let mut s = format!(
        "# Fitted by `cabledamp identify mr` to {source} ({} model, law: {}).\n[mr]\n",
        match fit.model {
            FitModel::Bingham => "Bingham",
            FitModel::BoucWen => "Bouc–Wen",
        },
        fit.law["form"].as_str().unwrap_or("?")
    );
    let list = |v: &serde_json::Value| -> String {
        let items: Vec<String> = v
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|x| format!("{}", x.as_f64().unwrap_or(f64::NAN)))
                    .collect()
            })
            .unwrap_or_default();
        format!("[{}]", items.join(", "))
    };
    let law = &fit.law;
    let table = law["form"] == "table";
    match fit.model {
        FitModel::Bingham => {
            s.push_str("model = \"bingham\"\n");
            if table {
                for k in ["current_a", "c0_n_s_per_m", "yield_force_n"] {
                    s.push_str(&format!("table_{k} = {}\n", list(&law[k])));
                }
            } else {
                for k in [
                    "c0_n_s_per_m",
                    "c0_n_s_per_m_per_a",
                    "yield_force_n",
                    "yield_force_n_per_a",
                ] {
                    s.push_str(&format!("{k} = {}\n", law[k]));
                }
            }
        }
        FitModel::BoucWen => {
            let MrModel::BoucWen { params, .. } = &fit.element else {
                unreachable!("a Bouc–Wen fit's element")
            };
            s.push_str("model = \"bouc-wen\"\nparameters = \"explicit\"\n");
            if table {
                for k in ["current_a", "alpha_n_per_m", "c0_n_s_per_m", "c1_n_s_per_m"] {
                    s.push_str(&format!("table_{k} = {}\n", list(&law[k])));
                }
            } else {
                for k in crate::case::EXPLICIT_AFFINE_FIELDS {
                    s.push_str(&format!("{k} = {}\n", law[k]));
                }
            }
            s.push_str(&format!(
                "k0_n_per_m = {}\nk1_n_per_m = {}\ngamma_per_m_n = {}\nbeta_per_m_n = {}\na = {}\nn = {}\nfilter_rate_per_s = {}\n",
                params.k0, params.k1, params.gamma, params.beta, params.a, params.n, params.filter_rate
            ));
        }
    }
    let currents: Vec<String> = fit
        .currents
        .iter()
        .map(|c| format!("{}", c.current_a))
        .collect();
    s.push_str(&format!("current_a = [{}]\n", currents.join(", ")));
    s.push_str(&format!(
        "# The records' motion: the amplitude study warns where it uses the law beyond.\nfitted_max_velocity_m_s = {}\nfitted_max_stroke_m = {}\n",
        fit.range.max_velocity_m_s, fit.range.max_stroke_m
    ));
    s
}

#[cfg(test)]
mod tests;
