//! What a simulation reports: the dissertation's σ_disp (its Eq. 3-15, σ² = E[qᵀM̂q] with
//! M̂ = M/(mL): the mean square of the displacement along the span), peak and RMS
//! displacements, the damper's force, stroke and energy, the energy balance, and for a free
//! decay the damping identified from the energy lost per cycle ([`energy_decay`]).

use super::control::Law;
use super::integrate::Stats;
use super::plant::{Plant, StateIndex};
use serde::Serialize;

/// ζ at one amplitude.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DecayPoint {
    /// Antinode amplitude, m.
    pub amplitude_m: f64,
    /// ζ.
    pub zeta: f64,
}

/// Time histories at the output rate.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Histories {
    /// t, s.
    pub time_s: Vec<f64>,
    /// Displacement at the load point (free decay: at the mode's antinode), m.
    pub load_point_m: Vec<f64>,
    /// Displacement at mid-span, m.
    pub midspan_m: Vec<f64>,
    /// Stroke, m.
    pub stroke_m: Vec<f64>,
    /// Element (or actuator) force, N.
    pub force_n: Vec<f64>,
    /// Coil current, A.
    pub current_a: Vec<f64>,
}

/// One simulated law.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// The law.
    pub control: String,
    /// The excitation.
    pub excitation: String,
    /// σ_disp, m.
    pub sigma_disp_m: f64,
    /// Peak |v| at the load point (free decay: the antinode), m.
    pub peak_disp_m: f64,
    /// RMS v there, m.
    pub rms_disp_m: f64,
    /// Peak |v(L/2)|, m.
    pub midspan_peak_m: f64,
    /// RMS v(L/2), m.
    pub midspan_rms_m: f64,
    /// RMS element force, N.
    pub rms_force_n: f64,
    /// Peak |element force|, N.
    pub peak_force_n: f64,
    /// Largest |stroke|, m.
    pub max_stroke_m: f64,
    /// Work done on the element (dissipated; the actuator's, for `active`), J.
    pub energy_dissipated_j: f64,
    /// Energy the other devices of a list dissipated, J (None for one device).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beside_dissipated_j: Option<f64>,
    /// Initial energy plus the load's work, J.
    pub energy_input_j: f64,
    /// (input − final − dissipated by the element, the cable and the other devices) / input.
    pub energy_balance: f64,
    /// The lowest running work done on the element over the run, J: never below 0 for a
    /// passive or semi-active element (an element that gave back more than it took would
    /// have created energy); the actuator's, for `active`.
    pub min_element_work_j: f64,
    /// Samples where the clipped law switched on with a desired force that is not dissipative.
    pub non_dissipative_commands: usize,
    /// Integrator steps accepted, rejected.
    pub steps: [usize; 2],
    /// Free decay: ζ per cycle of the released mode from the energy of the cable and the
    /// device, ζ = δ_E/√(16π² + δ_E²) with δ_E = ln(E_k/E_{k+1}), at the energy-equivalent
    /// antinode amplitude A_rel·(E_k·E_{k+1})^¼/√E_0 ([`energy_decay`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decay: Option<Vec<DecayPoint>>,
    /// Free decay: the prediction at the same amplitudes ([`crate::simulate::predicted`]: the
    /// damped nonlinear mode where it applies, else the first harmonic).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted: Option<Vec<DecayPoint>>,
    /// Free decay: the first harmonic's prediction alone (equivalent linearisation), the fast
    /// estimate beside it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted_first_harmonic: Option<Vec<DecayPoint>>,
    /// Stepped sine: the steady amplitude of each step (its second half's peaks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stepped: Option<Vec<StepPoint>>,
    /// What this run of a batch was given (absent outside a batch).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub batch: Option<BatchPoint>,
    /// What the reader of this run should know: energy created by the element, two modes
    /// beating at the antinode.
    pub warnings: Vec<String>,
    /// The histories, on request.
    #[serde(skip)]
    pub histories: Option<Histories>,
}

/// One frequency of a stepped sine.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StepPoint {
    /// The frequency, Hz.
    pub freq_hz: f64,
    /// Peak |v| at the load point over the step's second half, m.
    pub load_point_m: f64,
    /// Peak |v(L/2)| over the same, m.
    pub midspan_m: f64,
    /// Peak |element force| over the same, N.
    pub force_n: f64,
}

/// The values one run of `simulate --batch` was given.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct BatchPoint {
    /// Free decay: the antinode amplitude, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude_m: Option<f64>,
    /// Harmonic: the load amplitude; white noise: its RMS, N.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_n: Option<f64>,
    /// The coil current of the passive law, or the semi-active laws' on-current, A.
    pub current_a: f64,
    /// White noise: the seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// A stepped sine's step duration and frequencies (Hz), if the load is one.
fn stepped(load: &super::plant::Load) -> Option<(f64, Vec<f64>)> {
    let force = match load {
        super::plant::Load::Point { force, .. } | super::plant::Load::Uniform { force } => force,
        super::plant::Load::None => return None,
    };
    match force {
        super::plant::Signal::Stepped { omegas, step_s, .. } => Some((
            *step_s,
            omegas.iter().map(|w| w / std::f64::consts::TAU).collect(),
        )),
        _ => None,
    }
}

/// Collects samples.
pub struct Recorder {
    psi_load: Vec<f64>,
    psi_mid: Vec<f64>,
    keep: bool,
    h: Histories,
    sum_sigma: f64,
    sum_load: f64,
    sum_mid: f64,
    sum_force: f64,
    peak_load: f64,
    peak_mid: f64,
    peak_force: f64,
    max_stroke: f64,
    count: usize,
    bad_commands: usize,
    last_y: Vec<f64>,
    /// The mechanical energy at each sample, J.
    energy: Vec<f64>,
    min_work: f64,
    /// The energy the element held at the start, J (a release from the nonlinear mode starts
    /// it loaded): its work may fall that far below 0.
    pub preloaded_j: f64,
    /// A free decay's (period s, release amplitude m).
    released: Option<(f64, f64)>,
    /// A stepped sine's (step duration, frequencies in Hz) and each step's peaks.
    steps: Option<(f64, Vec<f64>)>,
    step_peaks: Vec<StepPoint>,
}

impl Recorder {
    /// A recorder reading the load point (or `antinode` for a free decay, released from the
    /// mode of period and amplitude `released`).
    pub fn new(p: &Plant, antinode: f64, released: Option<(f64, f64)>, keep: bool) -> Self {
        let psi_load = match &p.load {
            super::plant::Load::Point { at, .. } => p.cable.at(*at),
            _ => p.cable.at(antinode),
        };
        Self {
            psi_load,
            psi_mid: p.cable.at(0.5),
            keep,
            h: Histories::default(),
            sum_sigma: 0.0,
            sum_load: 0.0,
            sum_mid: 0.0,
            sum_force: 0.0,
            peak_load: 0.0,
            peak_mid: 0.0,
            peak_force: 0.0,
            max_stroke: 0.0,
            count: 0,
            bad_commands: 0,
            last_y: Vec::new(),
            energy: Vec::new(),
            min_work: 0.0,
            preloaded_j: 0.0,
            released,
            steps: stepped(&p.load),
            step_peaks: Vec::new(),
        }
    }

    /// Records the state at t.
    pub fn record(
        &mut self,
        p: &Plant,
        l: &StateIndex,
        law: &Law,
        t: f64,
        y: &[f64],
        current: f64,
    ) {
        let n = l.n;
        let dot = |a: &[f64]| a.iter().zip(&y[..n]).map(|(x, y)| x * y).sum::<f64>();
        let (v_load, v_mid) = (dot(&self.psi_load), dot(&self.psi_mid));
        let k = p.kinematics(l, y);
        let force = law.held_force(p, l, y, &k, current);
        // The decision this sample makes (held until the next).
        if matches!(law.control, super::Control::ClippedLqg { .. })
            && law.decide(p, l, y) > 0.0
            && law.desired(l, y) * k.du < 0.0
        {
            self.bad_commands += 1;
        }
        let mass = p.cable.mass_per_m * p.cable.length_m;
        self.sum_sigma += y[..n].iter().map(|q| q * q).sum::<f64>() / mass;
        self.sum_load += v_load * v_load;
        self.sum_mid += v_mid * v_mid;
        self.sum_force += force * force;
        self.peak_load = self.peak_load.max(v_load.abs());
        self.peak_mid = self.peak_mid.max(v_mid.abs());
        self.peak_force = self.peak_force.max(force.abs());
        self.max_stroke = self.max_stroke.max(k.u.abs());
        self.min_work = self.min_work.min(y[l.work + 1]);
        if self.released.is_some() {
            self.energy.push(p.energy(l, y));
        }
        if let Some((step_s, freqs)) = &self.steps {
            let k = ((t / step_s).floor().max(0.0) as usize).min(freqs.len() - 1);
            // The step's second half: the start-up transient of the step has decayed
            // by then when a step lasts several of the cable's time constants.
            if t - k as f64 * step_s >= 0.5 * step_s {
                if self.step_peaks.len() <= k {
                    self.step_peaks.resize(
                        k + 1,
                        StepPoint {
                            freq_hz: f64::NAN,
                            load_point_m: 0.0,
                            midspan_m: 0.0,
                            force_n: 0.0,
                        },
                    );
                }
                let s = &mut self.step_peaks[k];
                s.freq_hz = freqs[k];
                s.load_point_m = s.load_point_m.max(v_load.abs());
                s.midspan_m = s.midspan_m.max(v_mid.abs());
                s.force_n = s.force_n.max(force.abs());
            }
        }
        self.count += 1;
        self.h.time_s.push(t);
        self.h.load_point_m.push(v_load);
        if self.keep {
            self.h.midspan_m.push(v_mid);
            self.h.stroke_m.push(k.u);
            self.h.force_n.push(force);
            self.h.current_a.push(current);
        }
        self.last_y = y.to_vec();
    }

    /// The report.
    pub fn finish(self, p: &Plant, l: &StateIndex, law: &Law, e0: f64, stats: Stats) -> Run {
        let c = self.count.max(1) as f64;
        let y = &self.last_y;
        let (w_load, w_elem, w_cable) = (y[l.work], y[l.work + 1], y[l.work + 2]);
        let w_beside = y[l.work + 3];
        let input = e0 + w_load;
        let balance =
            (input - p.energy(l, y) - w_elem - w_cable - w_beside) / input.abs().max(1e-300);
        let mut warnings = Vec::new();
        // The integrator's tolerance on the work integral, relative to the energy in play.
        let floor = -1e-6 * input.abs().max(e0.abs()) - self.preloaded_j;
        if !matches!(law.control, super::Control::Active) && self.min_work < floor {
            warnings.push(format!(
                "{}: the element's work fell to {:.4e} J (of {:.4e} J put in): it gave back energy it had not taken, which no passive or semi-active element can",
                law.name, self.min_work, input
            ));
        }
        let length = p.cable.length_m;
        let moved = self.peak_load.max(self.peak_mid);
        if moved > crate::model::limits::SMALL_DISPLACEMENT_PER_LENGTH * length {
            warnings.push(format!(
                "{}: the cable moved {} m, {:.3} % of its {length:?} m span: beyond the small-displacement model, which leaves out the tension's change with the motion",
                law.name,
                crate::case::rules::sig(moved, 4),
                100.0 * moved / length
            ));
        }
        let decay = self.released.map(|(period, amplitude)| {
            let dt = self.h.time_s.get(1).map_or(f64::NAN, |t| t - self.h.time_s[0]);
            let points = energy_decay(&self.energy, dt, period, amplitude);
            if beats(&self.h.load_point_m, &self.energy) {
                warnings.push(format!(
                    "{}: the antinode's peaks rise and fall while the energy decays: two modes beat there, so peak picking would misread the decay; ζ is read from the energy lost per cycle",
                    law.name
                ));
            }
            points
        });
        Run {
            control: law.name.clone(),
            excitation: String::new(),
            sigma_disp_m: (self.sum_sigma / c).sqrt(),
            peak_disp_m: self.peak_load,
            rms_disp_m: (self.sum_load / c).sqrt(),
            midspan_peak_m: self.peak_mid,
            midspan_rms_m: (self.sum_mid / c).sqrt(),
            rms_force_n: (self.sum_force / c).sqrt(),
            peak_force_n: self.peak_force,
            max_stroke_m: self.max_stroke,
            energy_dissipated_j: w_elem,
            beside_dissipated_j: (!p.passive.is_empty()).then_some(w_beside),
            energy_input_j: input,
            energy_balance: balance,
            min_element_work_j: self.min_work,
            non_dissipative_commands: self.bad_commands,
            steps: [stats.accepted, stats.rejected],
            decay,
            predicted: None,
            predicted_first_harmonic: None,
            stepped: self.steps.is_some().then(|| {
                self.step_peaks
                    .iter()
                    .copied()
                    .filter(|s| s.freq_hz.is_finite())
                    .collect()
            }),
            batch: None,
            warnings,
            histories: self.keep.then_some(self.h),
        }
    }
}

/// ζ per cycle of a free decay from the mechanical energy `energy` sampled every `dt` s:
/// E_k at t_k = k·T (`period`, the released mode's; cubic interpolation between samples), and
/// for each cycle δ_E = ln(E_k/E_{k+1}), ζ = δ_E/√(16π² + δ_E²), at the amplitude
/// `amplitude`·(E_k·E_{k+1})^¼/√E_0 (the released antinode amplitude scaled by the energy).
///
/// Why the energy: a damped mode x = Re(v·e^{st}) has E(t) = e^{2σt}·(a + b·cos(2ω_d t + φ)),
/// so E(t + T)/E(t) = e^{2σT} exactly with T = 2π/ω_d, and δ_E = 4πζ/√(1 − ζ²) (twice the
/// logarithmic decrement); two modes that beat at one point exchange no energy (normal modes
/// are orthogonal in the energy), and a system without damping keeps E constant and reads 0.
/// Stops where E falls below 10⁻¹² of E_0 (the integrator's noise).
pub fn energy_decay(energy: &[f64], dt: f64, period: f64, amplitude: f64) -> Vec<DecayPoint> {
    let Some(&e0) = energy.first() else {
        return Vec::new();
    };
    if !(e0 > 0.0 && dt > 0.0 && period > 0.0) {
        return Vec::new();
    }
    let at = |t: f64| -> Option<f64> {
        let x = t / dt;
        let i = x.floor() as usize;
        if i + 1 >= energy.len() {
            return (i + 1 == energy.len() && x - i as f64 <= 1e-9).then(|| energy[i]);
        }
        // Four-point Lagrange on samples j..j+3 around x (two-point at the ends).
        let j = i.saturating_sub(1).min(energy.len().saturating_sub(4));
        if energy.len() < 4 {
            let f = x - i as f64;
            return Some(energy[i] * (1.0 - f) + energy[i + 1] * f);
        }
        let u = x - j as f64;
        let w = [
            -(u - 1.0) * (u - 2.0) * (u - 3.0) / 6.0,
            u * (u - 2.0) * (u - 3.0) / 2.0,
            -u * (u - 1.0) * (u - 3.0) / 2.0,
            u * (u - 1.0) * (u - 2.0) / 6.0,
        ];
        Some((0..4).map(|m| w[m] * energy[j + m]).sum())
    };
    let mut cycles = Vec::new();
    let mut k = 0;
    while let Some(e) = at(k as f64 * period) {
        if e.is_nan() || e <= 1e-12 * e0 {
            break;
        }
        cycles.push(e);
        k += 1;
    }
    let four_pi = 4.0 * std::f64::consts::PI;
    cycles
        .windows(2)
        .map(|w| {
            let delta = (w[0] / w[1]).ln();
            DecayPoint {
                amplitude_m: amplitude * (w[0] * w[1]).sqrt().sqrt() / e0.sqrt(),
                zeta: delta / (four_pi * four_pi + delta * delta).sqrt(),
            }
        })
        .collect()
}

/// Whether the displacement `v` at one point beats: a positive peak more than 1 % above the
/// one before while the energy never rose by more than 10⁻⁶ of itself between samples (a
/// passive free decay's peaks can rise only by an exchange between modes).
pub fn beats(v: &[f64], energy: &[f64]) -> bool {
    let peaks: Vec<f64> = (1..v.len().saturating_sub(1))
        .filter(|&i| v[i] > 0.0 && v[i] >= v[i - 1] && v[i] > v[i + 1])
        .map(|i| v[i])
        .collect();
    let rising = peaks.windows(2).any(|w| w[1] > 1.01 * w[0]);
    let decaying = energy.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-6));
    rising && decaying
}
