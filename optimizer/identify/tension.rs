//! The vibration method on the exact models (docs/model.md §13): the tension T, and with
//! bending the flexural rigidity EI, that make the case's cable, with every device it carries,
//! have the measured natural frequencies.
//!
//! The model frequency of cable mode n is Im S_n·ω0/2π, S_n the verified root
//! ([`crate::roots::solve_modes`]) of the case's [`crate::model::System`] at tension T: the
//! cable's λ², ξ = L√(T/EI) and c̄ follow T ([`ScenarioCable::at`]), and a device keeps its
//! physical mass, stiffness and damping (its nondimensional parameters move with T as in a
//! tension scenario). The unknowns θ = (ln T, ln EI) are fitted by weighted least squares,
//! Σ ((f_model − f_measured)/σ)², with Levenberg–Marquardt steps on a Jacobian of central
//! differences; the covariance of θ is (JᵀWJ)⁻¹ (scaled by the residuals' variance where σ is
//! not given), so that std T = T·√C₀₀. Beside it, the taut string's T = 4mL²(f_n/n)² per mode.

use crate::case::CheckedFile;
use crate::case::device::DeviceTemplate;
use crate::case::system::{ScenarioCable, system_at};
use crate::case::types::{CaseBending, Rigidity};
use crate::model::CableProperties;
use crate::roots::solve_modes;
use nalgebra::{DMatrix, DVector};

/// What to identify.
#[derive(Clone, Debug, PartialEq)]
pub struct TensionRequest {
    /// The measured natural frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Their standard deviations, Hz: one for all, one per frequency, or none (equal weights,
    /// the scatter estimated from the residuals).
    pub std_hz: Vec<f64>,
    /// The cable mode number of each frequency; empty: found (module docs of
    /// [`identify_tension`]).
    pub mode_numbers: Vec<usize>,
    /// Estimate the flexural rigidity too (the case's `[bending]` gives the ends and the
    /// first EI).
    pub bending: bool,
}

/// The identified cable.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TensionFit {
    /// T, N.
    pub tension_n: f64,
    /// Its standard deviation, N (`None` without scatter to estimate it from).
    pub tension_std_n: Option<f64>,
    /// EI, N·m², when estimated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flexural_rigidity_n_m2: Option<f64>,
    /// Its standard deviation, N·m², when estimated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flexural_rigidity_std_n_m2: Option<f64>,
    /// The cable mode of each measured frequency.
    pub mode_numbers: Vec<usize>,
    /// The measured frequencies, Hz.
    pub measured_hz: Vec<f64>,
    /// The fitted model's frequencies, Hz.
    pub model_hz: Vec<f64>,
    /// Model − measured, Hz.
    pub residuals_hz: Vec<f64>,
    /// 4mL²(f_n/n)² per mode: what the taut string would say, N.
    pub taut_string_tension_n: Vec<f64>,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// What the reader should know about the estimate.
    pub warnings: Vec<String>,
}

/// Why a tension cannot be identified.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TensionError {
    /// The request or the case does not make an identification (exit 2).
    #[error("{0}")]
    Input(String),
    /// The model could not be fitted.
    #[error("{0}")]
    Failed(String),
}

/// The highest mode number a frequency may be matched to.
pub const MAX_MODE_NUMBER: usize = 40;

/// The mode numbers tried for the lowest frequency when none are given.
const FIRST_MODES_TRIED: usize = 4;

/// Levenberg–Marquardt: at most this many iterations; converged when the step in θ is below
/// [`STEP_TOL`].
const MAX_ITERATIONS: usize = 60;
const STEP_TOL: f64 = 1e-10;

/// The central-difference step in θ = ln T, ln EI.
const DIFF_STEP: f64 = 1e-6;

/// The cable and devices of a fixed case, with the measured frequencies to fit.
struct Model<'a> {
    file: &'a CheckedFile,
    cable: CableProperties,
    values: Vec<Vec<f64>>,
    ends: Option<crate::model::Ends>,
    ei0: Option<f64>,
}

impl Model<'_> {
    /// The model's frequencies (Hz) of cable modes `modes` at tension T and, with bending,
    /// flexural rigidity EI.
    fn frequencies(&self, t: f64, ei: Option<f64>, modes: &[usize]) -> Result<Vec<f64>, String> {
        let factor = t / self.cable.tension_n;
        let bending = match (self.ends, ei.or(self.ei0)) {
            (Some(ends), Some(ei)) => Some(CaseBending {
                rigidity: Rigidity::Flexural(ei),
                ends,
            }),
            _ => self.file.bending,
        };
        let sc = ScenarioCable::at(
            &self.file.cable,
            self.file.intrinsic_damping_ratio,
            bending.as_ref(),
            factor,
        );
        let system = system_at(&self.file.devices, &self.values, &sc, false)
            .map_err(|p| format!("{}: {}", p.path, p.message))?;
        let top = modes.iter().copied().max().unwrap_or(1);
        let spectrum = solve_modes(&system, top);
        let omega0 = self.cable.omega0_rad_s() * factor.sqrt();
        modes
            .iter()
            .map(|&n| {
                spectrum
                    .cable(n)
                    .and_then(|m| m.s)
                    .map(|s| s.im * omega0 / std::f64::consts::TAU)
                    .ok_or_else(|| {
                        format!("cable mode {n} of the model was not found at T = {t:.6e} N")
                    })
            })
            .collect()
    }
}

/// One weighted least-squares fit for given mode numbers.
struct Fit {
    theta: Vec<f64>,
    model_hz: Vec<f64>,
    chi2: f64,
    jacobian: DMatrix<f64>,
    iterations: usize,
}

fn fit(
    model: &Model,
    measured: &[f64],
    sigma: &[f64],
    modes: &[usize],
    theta0: Vec<f64>,
) -> Result<Fit, String> {
    let eval = |theta: &[f64]| -> Result<Vec<f64>, String> {
        model.frequencies(theta[0].exp(), theta.get(1).map(|x| x.exp()), modes)
    };
    let chi2 = |f: &[f64]| -> f64 {
        f.iter()
            .zip(measured)
            .zip(sigma)
            .map(|((m, y), s)| ((m - y) / s).powi(2))
            .sum()
    };
    let p = theta0.len();
    let mut theta = theta0;
    let mut f = eval(&theta)?;
    let mut lambda = 1e-3;
    let mut iterations = 0;
    loop {
        let jacobian = jacobian(&eval, &theta, sigma)?;
        let r = DVector::from_iterator(
            measured.len(),
            f.iter()
                .zip(measured)
                .zip(sigma)
                .map(|((m, y), s)| (y - m) / s),
        );
        let jtj = jacobian.transpose() * &jacobian;
        let jtr = jacobian.transpose() * &r;
        let current = chi2(&f);
        if iterations >= MAX_ITERATIONS {
            return Ok(Fit {
                theta,
                model_hz: f,
                chi2: current,
                jacobian,
                iterations,
            });
        }
        iterations += 1;
        // Levenberg–Marquardt: raise λ until the step lowers χ² (or the step vanishes).
        let mut accepted = None;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for i in 0..p {
                a[(i, i)] *= 1.0 + lambda;
                a[(i, i)] += 1e-300;
            }
            let Some(step) = a.lu().solve(&jtr) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = theta.iter().zip(step.iter()).map(|(t, d)| t + d).collect();
            let size = step.amax();
            match eval(&trial) {
                Ok(ft) if chi2(&ft) <= current => {
                    accepted = Some((trial, ft, size));
                    lambda = (lambda / 10.0).max(1e-12);
                    break;
                }
                _ => lambda *= 10.0,
            }
            if size < STEP_TOL {
                break;
            }
        }
        match accepted {
            Some((t, ft, size)) => {
                theta = t;
                f = ft;
                if size < STEP_TOL {
                    let jacobian = self::jacobian(&eval, &theta, sigma)?;
                    return Ok(Fit {
                        chi2: chi2(&f),
                        theta,
                        model_hz: f,
                        jacobian,
                        iterations,
                    });
                }
            }
            None => {
                return Ok(Fit {
                    chi2: current,
                    theta,
                    model_hz: f,
                    jacobian,
                    iterations,
                });
            }
        }
    }
}

/// The model's frequencies at θ.
type Frequencies<'a> = dyn Fn(&[f64]) -> Result<Vec<f64>, String> + 'a;

/// ∂((f_model)/σ)/∂θ by central differences.
fn jacobian(eval: &Frequencies, theta: &[f64], sigma: &[f64]) -> Result<DMatrix<f64>, String> {
    let (m, p) = (sigma.len(), theta.len());
    let mut j = DMatrix::zeros(m, p);
    for k in 0..p {
        let mut up = theta.to_vec();
        let mut down = theta.to_vec();
        up[k] += DIFF_STEP;
        down[k] -= DIFF_STEP;
        let (fu, fd) = (eval(&up)?, eval(&down)?);
        for i in 0..m {
            j[(i, k)] = (fu[i] - fd[i]) / (2.0 * DIFF_STEP) / sigma[i];
        }
    }
    Ok(j)
}

/// The taut string's tension from mode n's frequency: 4mL²(f/n)².
pub fn taut_string_tension(cable: &CableProperties, freq_hz: f64, n: usize) -> f64 {
    4.0 * cable.mass_per_m * cable.length_m.powi(2) * (freq_hz / n as f64).powi(2)
}

/// Identifies the tension (and with `request.bending` the flexural rigidity) of `file`'s
/// cable, every device fixed at its value, from measured frequencies. Without mode numbers,
/// the lowest frequency is tried as modes 1 to 4 and the others numbered by their ratio to it
/// (the taut string's n·f1); the numbering that fits best is kept, and said.
pub fn identify_tension(
    file: &CheckedFile,
    request: &TensionRequest,
) -> Result<TensionFit, TensionError> {
    let input = |m: String| TensionError::Input(m);
    let cable = *file.cable.physical().ok_or_else(|| {
        input("identify tension needs a physical cable (length_m, mass_per_m, tension_n)".into())
    })?;
    for t in &file.devices {
        if let Some((name, _)) = t.params.iter().find(|(_, v)| v.is_free()) {
            return Err(input(format!(
                "{}.{name} is free: identify tension needs every device fixed (the installed one's values)",
                t.path
            )));
        }
    }
    let measured = &request.frequencies_hz;
    let sigma = weights(request)?;
    let scatter_given = !request.std_hz.is_empty();
    let ends = match (request.bending, &file.bending) {
        (false, _) => None,
        (true, Some(b)) => Some(b.ends),
        (true, None) => {
            return Err(input(
                "--estimate bending: the case needs a [bending] section (its ends, and EI as the first guess)".into(),
            ));
        }
    };
    let ei0 = ends.and_then(|_| {
        file.bending
            .and_then(|b| b.flexural_rigidity_n_m2(&file.cable))
    });
    let model = Model {
        file,
        cable,
        values: file.devices.iter().map(DeviceTemplate::nominal).collect(),
        ends,
        ei0,
    };
    let unknowns = if request.bending { 2 } else { 1 };
    let mut warnings = Vec::new();
    let numberings: Vec<Vec<usize>> = if request.mode_numbers.is_empty() {
        let found = numberings(measured, &mut warnings);
        if found.is_empty() {
            return Err(input(format!(
                "--frequencies-hz: no numbering of cable modes 1 to {MAX_MODE_NUMBER} fits their ratios (two of them round to the same mode, or a ratio needs a mode above {MAX_MODE_NUMBER}): give --mode-numbers"
            )));
        }
        found
    } else {
        check_numbers(&request.mode_numbers, measured.len())?;
        vec![request.mode_numbers.clone()]
    };
    let mut fits: Vec<(Fit, Vec<usize>)> = Vec::new();
    let mut first_error = None;
    for modes in numberings {
        let t0 = measured
            .iter()
            .zip(&modes)
            .map(|(&f, &n)| taut_string_tension(&cable, f, n))
            .fold(f64::INFINITY, f64::min);
        let mut theta0 = vec![t0.ln()];
        if let Some(ei) = ei0 {
            theta0.push(ei.ln());
        }
        match fit(&model, measured, &sigma, &modes, theta0) {
            Ok(f) => fits.push((f, modes)),
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    let m = measured.len();
    let Some((fit, modes)) = choose(fits, scatter_given, m, &mut warnings) else {
        return Err(TensionError::Failed(format!(
            "the model could not be fitted: {}",
            first_error.unwrap_or_default()
        )));
    };
    let std = uncertainty(&fit, scatter_given, m, unknowns, &mut warnings);
    let std = |k: usize| std.get(k).copied().flatten();
    let tension = fit.theta[0].exp();
    let rigidity = fit.theta.get(1).map(|x| x.exp());
    if !crate::model::limits::TENSION_N.contains(tension) {
        return Err(TensionError::Failed(format!(
            "the fit's tension {tension:.6e} N is outside the {}..{} N a cable model takes: check the frequencies, the mode numbers and the cable's data",
            crate::model::limits::TENSION_N.min,
            crate::model::limits::TENSION_N.max
        )));
    }
    let ratio = tension / cable.tension_n;
    if !(0.5..=2.0).contains(&ratio) {
        warnings.push(format!(
            "the identified tension is {ratio:.3} times the case's tension_n: check the mode numbers and the cable's length and mass"
        ));
    }
    if scatter_given && m > unknowns {
        let per_dof = fit.chi2 / (m - unknowns) as f64;
        if per_dof > 9.0 {
            warnings.push(format!(
                "the residuals are {:.1} times the stated scatter (χ²/dof = {per_dof:.1}): the model does not fit these frequencies within their uncertainty",
                per_dof.sqrt()
            ));
        }
    }
    if fit.iterations >= MAX_ITERATIONS {
        warnings.push(format!(
            "the fit stopped after {MAX_ITERATIONS} iterations without converging"
        ));
    }
    Ok(TensionFit {
        tension_n: tension,
        tension_std_n: std(0).map(|s| s * tension),
        flexural_rigidity_n_m2: rigidity,
        flexural_rigidity_std_n_m2: rigidity.and_then(|ei| std(1).map(|s| s * ei)),
        residuals_hz: fit
            .model_hz
            .iter()
            .zip(measured)
            .map(|(a, b)| a - b)
            .collect(),
        taut_string_tension_n: measured
            .iter()
            .zip(&modes)
            .map(|(&f, &n)| taut_string_tension(&cable, f, n))
            .collect(),
        model_hz: fit.model_hz,
        measured_hz: measured.clone(),
        mode_numbers: modes,
        iterations: fit.iterations,
        warnings,
    })
}

/// The standard deviation of each θ (ln T, ln EI: the relative error of each estimate) from
/// the covariance (JᵀWJ)⁻¹, scaled by χ²/(m − p) where σ was not given; `None` where there is
/// no scatter to estimate it from (said in `warnings`).
fn uncertainty(
    fit: &Fit,
    scatter_given: bool,
    m: usize,
    unknowns: usize,
    warnings: &mut Vec<String>,
) -> Vec<Option<f64>> {
    // Covariance of θ: (JᵀWJ)⁻¹, scaled by χ²/(m − p) where σ was not given.
    let jtj = fit.jacobian.transpose() * &fit.jacobian;
    let scale = if scatter_given {
        Some(1.0)
    } else if m > unknowns {
        Some(fit.chi2 / (m - unknowns) as f64)
    } else {
        let plural =
            |k: usize, one: &str, many: &str| format!("{k} {}", if k == 1 { one } else { many });
        warnings.push(format!(
            "{} for {}: no scatter to estimate the uncertainty from (give --frequency-std-hz, or more modes)",
            plural(m, "frequency", "frequencies"),
            plural(unknowns, "unknown", "unknowns")
        ));
        None
    };
    let covariance = jtj.try_inverse();
    if covariance.is_none() {
        warnings.push(
            "the frequencies do not determine every unknown (a singular Jacobian): no uncertainty"
                .into(),
        );
    }
    (0..fit.theta.len())
        .map(|k| {
            let c = covariance.as_ref()?;
            let v = c[(k, k)] * scale?;
            (v.is_finite() && v >= 0.0).then(|| v.sqrt())
        })
        .collect()
}

/// The measured frequencies' standard deviations, one per frequency (1 for all where none is
/// given); a request that is not one is refused by flag.
fn weights(request: &TensionRequest) -> Result<Vec<f64>, TensionError> {
    let input = |m: String| TensionError::Input(m);
    let measured = &request.frequencies_hz;
    if measured.is_empty() {
        return Err(input(
            "--frequencies-hz: give at least one frequency".into(),
        ));
    }
    if let Some((i, f)) = measured
        .iter()
        .enumerate()
        .find(|(_, f)| !(f.is_finite() && **f > 0.0))
    {
        return Err(input(format!(
            "--frequencies-hz: value {} is {f}: a frequency is a positive number",
            i + 1
        )));
    }
    let sigma: Vec<f64> = match request.std_hz.as_slice() {
        [] => vec![1.0; measured.len()],
        [s] => vec![*s; measured.len()],
        s if s.len() == measured.len() => s.to_vec(),
        s => {
            return Err(input(format!(
                "--frequency-std-hz: {} values for {} frequencies (give one, or one per frequency)",
                s.len(),
                measured.len()
            )));
        }
    };
    if let Some(s) = sigma.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        return Err(input(format!(
            "--frequency-std-hz: {s} is not a positive number"
        )));
    }
    Ok(sigma)
}

/// The fit whose numbering is kept: the lowest numbering that fits (module docs of
/// [`identify_tension`]); a tie is said in `warnings`.
fn choose(
    mut fits: Vec<(Fit, Vec<usize>)>,
    scatter_given: bool,
    m: usize,
    warnings: &mut Vec<String>,
) -> Option<(Fit, Vec<usize>)> {
    // The lowest numbering that fits: within the stated scatter (χ² at most 9 per frequency,
    // 3σ), or without one as well as the best to a factor 4 in χ². A taut string's modes
    // (2, 4, 6) at 4T have the frequencies of (1, 2, 3) at T, and frequencies alone cannot
    // tell them apart; a higher numbering is taken only where the lower ones do not fit.
    let least = fits.iter().map(|f| f.0.chi2).fold(f64::INFINITY, f64::min);
    let fits_well = |chi2: f64| {
        if scatter_given {
            chi2 <= 9.0 * m as f64
        } else {
            chi2 <= 4.0 * least + 1e-12 * m as f64
        }
    };
    let alike: Vec<&Vec<usize>> = fits
        .iter()
        .filter(|f| fits_well(f.0.chi2))
        .map(|f| &f.1)
        .collect();
    if alike.len() > 1 {
        warnings.push(format!(
            "the frequencies fit the mode numbers {} equally well: taken {:?}, the lowest (give --mode-numbers if the lowest measured mode is not the cable's first)",
            alike
                .iter()
                .map(|m| format!("{m:?}"))
                .collect::<Vec<_>>()
                .join(", "),
            alike[0]
        ));
    }
    let chosen = fits.iter().position(|f| fits_well(f.0.chi2)).or_else(|| {
        fits.iter()
            .enumerate()
            .min_by(|a, b| a.1.0.chi2.total_cmp(&b.1.0.chi2))
            .map(|(i, _)| i)
    });
    chosen.map(|i| fits.swap_remove(i))
}

/// Refuses mode numbers that are not one per frequency, distinct, in 1..=[`MAX_MODE_NUMBER`].
fn check_numbers(numbers: &[usize], count: usize) -> Result<(), TensionError> {
    let bad = |m: String| Err(TensionError::Input(format!("--mode-numbers: {m}")));
    if numbers.len() != count {
        return bad(format!("{} numbers for {count} frequencies", numbers.len()));
    }
    if let Some(n) = numbers.iter().find(|&&n| n == 0 || n > MAX_MODE_NUMBER) {
        return bad(format!("{n} is outside 1..={MAX_MODE_NUMBER}"));
    }
    for (i, n) in numbers.iter().enumerate() {
        if numbers[..i].contains(n) {
            return bad(format!("mode {n} is given twice"));
        }
    }
    Ok(())
}

/// The numberings tried without mode numbers: the lowest frequency as mode k (1 to
/// [`FIRST_MODES_TRIED`]), each other one as the nearest multiple of f_min/k, where those are
/// distinct.
fn numberings(measured: &[f64], warnings: &mut Vec<String>) -> Vec<Vec<usize>> {
    let lowest = measured.iter().copied().fold(f64::INFINITY, f64::min);
    if measured.len() == 1 {
        warnings.push(
            "one frequency: it is taken as cable mode 1 (give --mode-numbers for another)".into(),
        );
        return vec![vec![1]];
    }
    (1..=FIRST_MODES_TRIED)
        .filter_map(|k| {
            let numbers: Vec<usize> = measured
                .iter()
                .map(|&f| ((f / lowest) * k as f64).round().max(1.0) as usize)
                .collect();
            let distinct = numbers
                .iter()
                .enumerate()
                .all(|(i, n)| !numbers[..i].contains(n));
            (distinct && numbers.iter().all(|&n| n <= MAX_MODE_NUMBER)).then_some(numbers)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::galerkin::galerkin_roots;
    use crate::model::{CableModel, Closed, Device};
    use std::f64::consts::PI;

    /// A 93 m stay whose λ² (about 1e-10 with EA = 1 N) leaves it the taut string, its
    /// tension_n (4.5 MN) the first guess of a true 5.017 MN.
    const CABLE: &str = "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 4.5e6\naxial_stiffness_n = 1.0\ndiameter_m = 0.225\n";
    const L: f64 = 93.0;
    const M: f64 = 114.09;
    const T: f64 = 5.017e6;

    fn file(extra: &str) -> CheckedFile {
        crate::case::read_cable(&format!("{CABLE}{extra}"), "test.toml").expect("the case reads")
    }

    fn request(frequencies_hz: Vec<f64>) -> TensionRequest {
        TensionRequest {
            frequencies_hz,
            std_hz: Vec::new(),
            mode_numbers: Vec::new(),
            bending: false,
        }
    }

    fn string_hz(n: usize, t: f64) -> f64 {
        n as f64 / (2.0 * L) * (t / M).sqrt()
    }

    #[test]
    fn the_taut_string_gives_back_its_tension_and_mode_numbers() {
        let measured: Vec<f64> = [1, 2, 3, 4].map(|n| string_hz(n, T)).to_vec();
        let fit = identify_tension(&file(""), &request(measured)).expect("it fits");
        assert!((fit.tension_n / T - 1.0).abs() < 1e-8, "{}", fit.tension_n);
        assert_eq!(fit.mode_numbers, vec![1, 2, 3, 4]);
        for t in &fit.taut_string_tension_n {
            assert!((t / T - 1.0).abs() < 1e-12);
        }
        // The string's harmonics fit (2, 4, 6, 8) at T/4 no better: the lowest is kept, and
        // the ambiguity said.
        assert!(
            fit.warnings.iter().any(|w| w.contains("equally well")),
            "{:?}",
            fit.warnings
        );
    }

    #[test]
    fn a_hinged_beam_gives_back_tension_and_flexural_rigidity() {
        // The hinged tensioned beam's closed form (docs/model.md §13): (f_n/n)² = T/(4mL²) +
        // n²π²EI/(4mL⁴), against the project's beam characteristic function; the case's EI
        // (2·10⁷) and T are the first guesses.
        let ei = 4.0e6;
        let measured: Vec<f64> = (1..=8)
            .map(|n| {
                let n = n as f64;
                (n / (2.0 * L) * (T / M).sqrt())
                    * (1.0 + (n * PI).powi(2) * ei / (T * L * L)).sqrt()
            })
            .collect();
        let bending = "flexural_rigidity_n_m2 = 2.0e7\nends = \"hinged\"\n";
        let fit = identify_tension(
            &file(bending),
            &TensionRequest {
                mode_numbers: (1..=8).collect(),
                bending: true,
                ..request(measured.clone())
            },
        )
        .expect("it fits");
        assert!(
            (fit.tension_n / T - 1.0).abs() < 1e-10,
            "T = {}",
            fit.tension_n
        );
        let found = fit.flexural_rigidity_n_m2.expect("estimated");
        assert!((found / ei - 1.0).abs() < 1e-8, "EI = {found}");
        // Neglecting the bending: the taut string's T rises with n (mode 8 over mode 1).
        let t = &fit.taut_string_tension_n;
        assert!(t[7] / t[0] > 1.01, "{t:?}");
        // Tension alone on the same frequencies: EI fixed at the case's 2·10⁷, a worse fit.
        let stiff = identify_tension(
            &file(bending),
            &TensionRequest {
                mode_numbers: (1..=8).collect(),
                ..request(measured)
            },
        )
        .expect("it fits");
        assert!((stiff.tension_n / T - 1.0).abs() > 1e-3);
    }

    #[test]
    fn an_installed_damper_is_in_the_model() {
        // A dashpot of 2 MN·s/m at 0.05 L (ξ ≈ 2.4 at the true tension, nearly pinning the
        // cable there) raises the frequencies by up to 5 %. The "measured" ones come from
        // the independent Galerkin model (160 sines) at the true tension; the fit with the
        // damper in the case gives T back, the taut string over-estimates it.
        let c = 2.0e6;
        let omega0 = PI / L * (T / M).sqrt();
        let xi = c / (2.0 * M * L * omega0);
        let closed = Closed::new(CableModel::Taut, Device::Viscous { coef: xi }, 0.05);
        let measured: Vec<f64> = galerkin_roots(&closed, 160)
            .into_iter()
            .filter(|s| s.im > 1e-6)
            .take(4)
            .map(|s| s.im * omega0 / (2.0 * PI))
            .collect();
        let device =
            format!("[[devices]]\nkind = \"viscous\"\nposition = 0.05\ndamping_n_s_per_m = {c}\n");
        let fit = identify_tension(
            &file(&device),
            &TensionRequest {
                mode_numbers: vec![1, 2, 3, 4],
                ..request(measured)
            },
        )
        .expect("it fits");
        // Measured: the Galerkin model's T back to 1e-9 here.
        assert!(
            (fit.tension_n / T - 1.0).abs() < 1e-7,
            "T = {}",
            fit.tension_n
        );
        for t in &fit.taut_string_tension_n {
            assert!(t / T - 1.0 > 0.1, "taut string {t}");
        }
    }

    #[test]
    fn bad_requests_are_refused_by_name() {
        let f = file("");
        let refused = |r: TensionRequest, want: &str| match identify_tension(&f, &r) {
            Err(TensionError::Input(m)) => assert!(m.contains(want), "{want}: {m}"),
            other => panic!("{want}: {other:?}"),
        };
        refused(request(vec![]), "at least one");
        refused(request(vec![1.0, f64::NAN]), "value 2 is NaN");
        refused(request(vec![1.0, -2.0]), "value 2 is -2");
        refused(
            TensionRequest {
                mode_numbers: vec![1, 1],
                ..request(vec![1.0, 2.0])
            },
            "mode 1 is given twice",
        );
        refused(
            TensionRequest {
                mode_numbers: vec![1],
                ..request(vec![1.0, 2.0])
            },
            "1 numbers for 2 frequencies",
        );
        refused(
            TensionRequest {
                std_hz: vec![0.1, 0.1, 0.1],
                ..request(vec![1.0, 2.0])
            },
            "3 values for 2 frequencies",
        );
        refused(
            TensionRequest {
                bending: true,
                ..request(vec![1.0, 2.0])
            },
            "[bending]",
        );
    }
}

#[cfg(test)]
mod noisy {
    use super::*;

    /// The 93 m stay as a clamped tensioned beam (EI = 4·10⁶ N·m²), bare or with a
    /// 2 MN·s/m dashpot at 0.05 L; tension_n (4.5 MN) the first guess of a true 5.017 MN.
    fn file(device: bool) -> CheckedFile {
        let mut text = String::from(
            "[cable]\nlength_m = 93.0\nmass_per_m = 114.09\ntension_n = 4.5e6\naxial_stiffness_n = 1.0\ndiameter_m = 0.225\nflexural_rigidity_n_m2 = 4.0e6\nends = \"clamped\"\n",
        );
        if device {
            text.push_str(
                "[[devices]]\nkind = \"viscous\"\nposition = 0.05\ndamping_n_s_per_m = 2.0e6\n",
            );
        }
        crate::case::read_cable(&text, "test.toml").expect("the case reads")
    }

    #[test]
    fn the_exact_beam_s_frequencies_with_noise_give_the_tension_within_one_percent() {
        // Modes 1..6 of the exact model at T = 5.017 MN, each perturbed by up to ±0.1 %
        // (a fixed pattern), σ = 0.1 % of each: T comes back within 1 %, with and without the
        // damper in the model; the taut string's 4mL²(f/n)² is off by more (bending, and the
        // dashpot's pinning).
        let t_true = 5.017e6;
        let pattern = [0.8, -1.0, 0.3, 0.9, -0.6, -0.2];
        for device in [false, true] {
            let f = file(device);
            let model = Model {
                file: &f,
                cable: *f.cable.physical().unwrap(),
                values: f.devices.iter().map(DeviceTemplate::nominal).collect(),
                ends: None,
                ei0: None,
            };
            let modes: Vec<usize> = (1..=6).collect();
            let exact = model.frequencies(t_true, None, &modes).unwrap();
            let measured: Vec<f64> = exact
                .iter()
                .zip(pattern)
                .map(|(f, p)| f * (1.0 + 1e-3 * p))
                .collect();
            let fit = identify_tension(
                &f,
                &TensionRequest {
                    frequencies_hz: measured.clone(),
                    std_hz: measured.iter().map(|f| 1e-3 * f).collect(),
                    mode_numbers: modes.clone(),
                    bending: false,
                },
            )
            .unwrap();
            let error = fit.tension_n / t_true - 1.0;
            assert!(error.abs() < 0.01, "damper {device}: T off by {error}");
            let std = fit.tension_std_n.unwrap() / t_true;
            assert!(std > 0.0 && std < 0.01, "damper {device}: std {std}");
            let taut_worst = fit
                .taut_string_tension_n
                .iter()
                .map(|t| (t / t_true - 1.0).abs())
                .fold(0.0, f64::max);
            assert!(
                taut_worst > 3.0 * error.abs(),
                "damper {device}: taut {taut_worst}"
            );
            eprintln!(
                "damper {device}: T error {:.4} % (std {:.4} %), taut string worst {:.3} %",
                100.0 * error,
                100.0 * std,
                100.0 * taut_worst
            );
        }
    }
}
