//! What a simulation reports: the dissertation's σ_disp (its Eq. 3-15, σ² = E[qᵀM̂q] with
//! M̂ = M/(mL): the mean square of the displacement along the span), peak and RMS
//! displacements, the damper's force, stroke and energy, the energy balance, and for a free
//! decay the damping identified from successive peaks.

use super::control::Law;
use super::integrate::Stats;
use super::system::{Layout, Plant};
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
    /// Initial energy plus the load's work, J.
    pub energy_input_j: f64,
    /// (input − final − dissipated by the element and the cable) / input.
    pub energy_balance: f64,
    /// Samples where the clipped law switched on with a desired force that is not dissipative.
    pub non_dissipative_commands: usize,
    /// Integrator steps accepted, rejected.
    pub steps: [usize; 2],
    /// Free decay: ζ from successive peaks at the antinode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decay: Option<Vec<DecayPoint>>,
    /// Free decay: the equivalent-linearisation prediction at the same amplitudes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted: Option<Vec<DecayPoint>>,
    /// Stepped sine: the steady amplitude of each step (its second half's peaks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stepped: Option<Vec<StepPoint>>,
    /// What this run of a batch was given (absent outside a batch).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub batch: Option<BatchPoint>,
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
fn stepped(load: &super::system::Load) -> Option<(f64, Vec<f64>)> {
    let force = match load {
        super::system::Load::Point { force, .. } | super::system::Load::Uniform { force } => force,
        super::system::Load::None => return None,
    };
    match force {
        super::system::Signal::Stepped { omegas, step_s, .. } => Some((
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
    /// A stepped sine's (step duration, frequencies in Hz) and each step's peaks.
    steps: Option<(f64, Vec<f64>)>,
    step_peaks: Vec<StepPoint>,
}

impl Recorder {
    /// A recorder reading the load point (or `antinode` for a free decay).
    pub fn new(p: &Plant, antinode: f64, keep: bool) -> Self {
        let psi_load = match &p.load {
            super::system::Load::Point { at, .. } => p.cable.at(*at),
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
            steps: stepped(&p.load),
            step_peaks: Vec::new(),
        }
    }

    /// Records the state at t.
    pub fn record(&mut self, p: &Plant, l: &Layout, law: &Law, t: f64, y: &[f64], current: f64) {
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
    pub fn finish(self, p: &Plant, l: &Layout, law: &Law, e0: f64, stats: Stats) -> Run {
        let c = self.count.max(1) as f64;
        let y = &self.last_y;
        let (w_load, w_elem, w_cable) = (y[l.work], y[l.work + 1], y[l.work + 2]);
        let input = e0 + w_load;
        let balance = (input - p.energy(l, y) - w_elem - w_cable) / input.abs().max(1e-300);
        let decay =
            matches!(p.load, super::system::Load::None).then(|| decay_peaks(&self.h.load_point_m));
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
            energy_input_j: input,
            energy_balance: balance,
            non_dissipative_commands: self.bad_commands,
            steps: [stats.accepted, stats.rejected],
            decay,
            predicted: None,
            stepped: self.steps.is_some().then(|| {
                self.step_peaks
                    .iter()
                    .copied()
                    .filter(|s| s.freq_hz.is_finite())
                    .collect()
            }),
            batch: None,
            histories: self.keep.then_some(self.h),
        }
    }
}

/// ζ from successive positive peaks p_k, p_{k+1} of a decaying signal: δ = ln(p_k/p_{k+1}),
/// ζ = δ/√(4π² + δ²), at the amplitude √(p_k·p_{k+1}). Peaks are located by a parabola
/// through the three samples around each local maximum.
pub fn decay_peaks(v: &[f64]) -> Vec<DecayPoint> {
    let mut peaks = Vec::new();
    for i in 1..v.len().saturating_sub(1) {
        if v[i] > 0.0 && v[i] >= v[i - 1] && v[i] > v[i + 1] {
            let (a, b, c) = (v[i - 1], v[i], v[i + 1]);
            let denom = a - 2.0 * b + c;
            let peak = if denom < 0.0 {
                b - 0.125 * (a - c).powi(2) / denom
            } else {
                b
            };
            peaks.push(peak);
        }
    }
    peaks
        .windows(2)
        .filter(|w| w[1] > 0.0 && w[0] > w[1])
        .map(|w| {
            let delta = (w[0] / w[1]).ln();
            DecayPoint {
                amplitude_m: (w[0] * w[1]).sqrt(),
                zeta: delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt(),
            }
        })
        .collect()
}
