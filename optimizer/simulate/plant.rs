//! The cable with its device in the time domain: the modal cable of [`crate::model::modal_cable`], a TMD
//! mass on its spring or an element to ground, the MR element as a force law
//! ([`crate::model::mr`]) and the excitation, as one first-order system with the work
//! integrals that make the energy balance checkable.
//!
//! State: η, η̇ (cable), then y, ẏ (a TMD's mass), the element's internal states, the
//! controller's states, and the work done by the load, on the element and by the cable's own
//! damping.

pub use crate::design::PassiveKind;
use crate::model::modal_cable::CableTd;
use crate::model::mr::{MrElement, MrModel};
use nalgebra::DMatrix;

/// The device's linear part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mount {
    /// A mass on a spring to the cable, the element in parallel with the spring.
    Tmd {
        /// M, kg.
        mass_kg: f64,
        /// K, N/m.
        stiffness_n_per_m: f64,
    },
    /// The element between the cable and ground.
    Grounded,
}

/// A device of a list beside the one that carries the element, linear as designed, at its
/// own point of the cable.
#[derive(Clone, Debug, PartialEq)]
pub struct Passive {
    /// ξ = x/L.
    pub position: f64,
    /// ψ at the device.
    pub psi: Vec<f64>,
    /// What it is.
    pub kind: PassiveKind,
}

impl PassiveKind {
    /// The force on the cable (N, against its displacement), the rates of its states and
    /// the power its dashpot dissipates (W), at cable displacement `v` and velocity `dv`.
    fn force(&self, v: f64, dv: f64, z: &[f64], rates: &mut [f64]) -> (f64, f64) {
        match *self {
            PassiveKind::Tuned {
                mass_kg,
                stiffness_n_per_m,
                damping_n_s_per_m,
            } => {
                let (u, du) = (v - z[0], dv - z[1]);
                let f = stiffness_n_per_m * u + damping_n_s_per_m * du;
                rates[0] = z[1];
                rates[1] = f / mass_kg;
                (f, damping_n_s_per_m * du * du)
            }
            PassiveKind::Dashpot {
                damping_n_s_per_m: c,
                parallel_n_per_m: kp,
                support_n_per_m: None,
            } => (c * dv + kp * v, c * dv * dv),
            PassiveKind::Dashpot {
                damping_n_s_per_m: c,
                parallel_n_per_m: kp,
                support_n_per_m: Some(ks),
            } => {
                // The node w between the core (C ∥ K_p, from the cable) and the support
                // (K_s, to ground): K_s·w = C·(v̇ − ẇ) + K_p·(v − w).
                let w = z[0];
                let dw = dv + (kp * (v - w) - ks * w) / c;
                rates[0] = dw;
                (ks * w, c * (dv - dw) * (dv - dw))
            }
            PassiveKind::Spring { stiffness_n_per_m } => (stiffness_n_per_m * v, 0.0),
        }
    }

    /// The energy it stores, J.
    fn energy(&self, v: f64, z: &[f64]) -> f64 {
        match *self {
            PassiveKind::Tuned {
                mass_kg,
                stiffness_n_per_m,
                ..
            } => 0.5 * mass_kg * z[1] * z[1] + 0.5 * stiffness_n_per_m * (v - z[0]).powi(2),
            PassiveKind::Dashpot {
                parallel_n_per_m: kp,
                support_n_per_m,
                ..
            } => match support_n_per_m {
                Some(ks) => 0.5 * ks * z[0] * z[0] + 0.5 * kp * (v - z[0]).powi(2),
                None => 0.5 * kp * v * v,
            },
            PassiveKind::Spring { stiffness_n_per_m } => 0.5 * stiffness_n_per_m * v * v,
        }
    }

    /// Its dashpot's relaxation rate at the cable point with reach Σψ² (1/s), for the
    /// explicit integrator's step.
    pub fn rate(&self, reach: f64) -> f64 {
        match *self {
            PassiveKind::Tuned {
                mass_kg,
                damping_n_s_per_m,
                ..
            } => damping_n_s_per_m * (reach + 1.0 / mass_kg),
            PassiveKind::Dashpot {
                damping_n_s_per_m: c,
                parallel_n_per_m: kp,
                support_n_per_m,
            } => match support_n_per_m {
                Some(ks) => (ks + kp) / c,
                None => c * reach,
            },
            PassiveKind::Spring { .. } => 0.0,
        }
    }
}

/// The element as integrated. Bingham's sgn(u̇) becomes an elasto-plastic friction slider: a
/// spring of fixed stiffness k_e = F_ref/δ in series with a slip element whose limit is the
/// commanded yield force F_y(I). Its state is the slider's force over F_ref, z = f/F_ref, and
/// F = C0(I)·u̇ + F_ref·z with ż = (u̇/δ)·(1 − (z/r)²) while loading and u̇/δ while unloading,
/// r = F_y(I)/F_ref (the Bouc–Wen form with n = 2): Bingham's force once the stroke exceeds
/// the pre-yield displacement r·δ, and a form an explicit integrator can step through.
///
/// F_ref is the yield force at the highest current the run commands, so that the spring's
/// stiffness does not depend on the command: the stored energy f²/(2k_e) then changes only by
/// the element's own motion, and a command that lowers the slip limit below the slider's force
/// makes it slip at once ([`Element::command`]), which dissipates. With k_e fixed, the work
/// done on the element, ∫F·u̇ dt = f²/(2k_e) + ∫f·(u̇ − ḟ/k_e) dt + ∫C0·u̇² dt, is never
/// negative under any command history (the slip term's integrand is f·u̇·(z/r)² ≥ 0 while
/// loading, 0 while unloading). A slider whose spring were scaled by the command (k_e = F_y/δ)
/// would release energy it never stored each time the current rose under load.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// The force law over the current.
    pub model: MrModel,
    /// Bingham's pre-yield displacement δ at the reference yield force, m.
    pub pre_yield_m: f64,
    /// F_ref: the Bingham yield force at the highest current of the run, N (the slider's
    /// stiffness is F_ref/δ at every current).
    pub reference_yield_n: f64,
}

impl Element {
    /// The element of `model` with pre-yield displacement `pre_yield_m` at the yield force of
    /// `top_current_a`, the highest current the run commands.
    pub fn new(model: MrModel, pre_yield_m: f64, top_current_a: f64) -> Self {
        let reference_yield_n = match model.at(top_current_a) {
            MrElement::Bingham { yield_force, .. } => yield_force,
            _ => 0.0,
        };
        Self {
            model,
            pre_yield_m,
            reference_yield_n,
        }
    }

    /// Internal states.
    pub fn states(&self) -> usize {
        match self.model {
            MrModel::Viscous { .. } => 0,
            MrModel::Bingham { .. } => 1,
            MrModel::BoucWen { .. } => crate::model::mr::BOUC_WEN_STATES,
        }
    }

    /// Internal states at rest with the coil at `current_a`.
    pub fn rest(&self, current_a: f64) -> Vec<f64> {
        match self.model {
            MrModel::Bingham { .. } => vec![0.0],
            _ => self.model.at(current_a).rest_state(),
        }
    }

    /// The slip limit at `current_a` over F_ref, r (0 where the slider holds no force).
    fn slip_ratio(&self, yield_force: f64) -> f64 {
        if self.reference_yield_n > 0.0 {
            yield_force / self.reference_yield_n
        } else {
            0.0
        }
    }

    /// The coil switched to `current_a` with the element in states `z`: a Bingham slider
    /// whose force exceeds the new slip limit slips to it at once (the energy it loses is
    /// dissipated, none is released into the cable).
    pub fn command(&self, z: &mut [f64], current_a: f64) {
        if let MrElement::Bingham { yield_force, .. } = self.model.at(current_a) {
            let r = self.slip_ratio(yield_force);
            z[0] = z[0].clamp(-r, r);
        }
    }

    /// The energy the element stores at stroke u in states `z` at `current_a`, J: the
    /// slider's spring F_ref·δ·z²/2; Spencer's hysteresis αz²/(2A) and springs k0(u − y)²/2,
    /// k1·u²/2.
    pub fn stored_energy(&self, u: f64, z: &[f64], current_a: f64) -> f64 {
        match self.model.at(current_a) {
            MrElement::Bingham { .. } => {
                0.5 * self.reference_yield_n * self.pre_yield_m * z[0] * z[0]
            }
            MrElement::BoucWen { params: p, .. } => {
                let alpha = p.coefficients.at(z[2]).alpha;
                0.5 * alpha * z[1] * z[1] / p.a
                    + 0.5 * p.k0 * (u - z[0]).powi(2)
                    + 0.5 * p.k1 * u * u
            }
            MrElement::Viscous { .. } => 0.0,
        }
    }

    /// The force at stroke u, velocity du, states `z`, current `current_a`.
    pub fn force(&self, u: f64, du: f64, z: &[f64], current_a: f64) -> f64 {
        match self.model.at(current_a) {
            MrElement::Bingham { c0, .. } => c0 * du + self.reference_yield_n * z[0],
            e => e.force(u, du, z),
        }
    }

    /// The states' rates.
    pub fn rates(&self, u: f64, du: f64, z: &[f64], current_a: f64, out: &mut [f64]) {
        match self.model.at(current_a) {
            MrElement::Bingham { yield_force, .. } => {
                let r = self.slip_ratio(yield_force);
                out[0] = if r > 0.0 {
                    let loading = du * z[0] > 0.0;
                    let q = z[0] / r;
                    du / self.pre_yield_m * if loading { 1.0 - q * q } else { 1.0 }
                } else {
                    0.0
                };
            }
            e => {
                let command = e.command_v();
                e.rates(u, du, z, command, out)
            }
        }
    }
}

/// What drives the cable.
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// Nothing (free decay).
    None,
    /// A point force F(t) at ξ.
    Point {
        /// ξ = x/L.
        at: f64,
        /// F(t), N.
        force: Signal,
    },
    /// A uniform load of total force F(t) (F/L per metre).
    Uniform {
        /// F(t), N.
        force: Signal,
    },
}

/// A force history.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    /// F·sin(ωt).
    Harmonic {
        /// F, N.
        amplitude_n: f64,
        /// ω, rad/s.
        omega: f64,
    },
    /// F·sin at ω_k for `step_s` seconds each, k = 0, 1, …, the phase continuous across the
    /// steps (a stepped sine).
    Stepped {
        /// F, N.
        amplitude_n: f64,
        /// ω_k, rad/s.
        omegas: Vec<f64>,
        /// Each step's duration, s.
        step_s: f64,
    },
    /// Samples every `dt` seconds, linearly interpolated.
    Samples {
        /// Interval, s.
        dt: f64,
        /// Values, N.
        values: Vec<f64>,
    },
}

impl Signal {
    /// The value at t.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Harmonic { amplitude_n, omega } => amplitude_n * (omega * t).sin(),
            Signal::Stepped {
                amplitude_n,
                omegas,
                step_s,
            } => {
                let k = ((t / step_s).floor().max(0.0) as usize).min(omegas.len() - 1);
                // The phase at the start of step k: Σ_{j<k} ω_j·step (continuous force).
                let start: f64 = omegas[..k].iter().map(|w| w * step_s).sum();
                amplitude_n * (start + omegas[k] * (t - k as f64 * step_s)).sin()
            }
            Signal::Samples { dt, values } => {
                let x = t / dt;
                let i = x.floor().max(0.0) as usize;
                if i + 1 >= values.len() {
                    return *values.last().unwrap_or(&0.0);
                }
                let f = x - i as f64;
                values[i] * (1.0 - f) + values[i + 1] * f
            }
        }
    }
}

/// The whole model.
#[derive(Clone, Debug)]
pub struct Plant {
    /// The cable.
    pub cable: CableTd,
    /// Mass-proportional damping rate a = 2ζ_jω_j, 1/s.
    pub damping_rate: f64,
    /// Device position ξ.
    pub position: f64,
    /// ψ at the device.
    pub psi_device: Vec<f64>,
    /// The device's linear part.
    pub mount: Mount,
    /// The element.
    pub element: Element,
    /// The other devices of a list, linear as designed (none for one device).
    pub passive: Vec<Passive>,
    /// The load.
    pub load: Load,
    /// ψ at the load point (point loads) or the uniform shape.
    pub psi_load: Vec<f64>,
    /// ψ at each accelerometer of the LQG filter.
    pub sensors_psi: Vec<Vec<f64>>,
}

/// Indices into the state.
#[derive(Clone, Copy, Debug)]
pub struct StateIndex {
    /// Modal coordinates.
    pub n: usize,
    /// First index of the TMD's y, ẏ (if any).
    pub mass: Option<usize>,
    /// First state of the other devices (each its [`PassiveKind::states`], in order).
    pub passive: usize,
    /// First element state.
    pub element: usize,
    /// Element states.
    pub element_len: usize,
    /// First controller state.
    pub control: usize,
    /// Controller states.
    pub control_len: usize,
    /// The work integrals: load, element, cable damping, the other devices' dashpots.
    pub work: usize,
}

impl StateIndex {
    /// The state's length.
    pub fn len(&self) -> usize {
        self.work + 4
    }
    /// Never empty.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Writes an orbit's state at t = 0 into `y`: the modal coordinates and rates, a TMD's
    /// mass, the element's internal states and a device list's other devices' (docs/model.md
    /// §11.4).
    pub fn start_on(&self, y: &mut [f64], orbit: &crate::amplitude::periodic::Release) {
        let n = self.n;
        y[..n].copy_from_slice(&orbit.eta);
        y[n..2 * n].copy_from_slice(&orbit.rate);
        if let (Some(m), Some(state)) = (self.mass, orbit.mass) {
            y[m..m + 2].copy_from_slice(&state);
        }
        y[self.element..self.element + self.element_len].copy_from_slice(&orbit.element);
        debug_assert_eq!(orbit.beside.len(), self.element - self.passive);
        y[self.passive..self.passive + orbit.beside.len()].copy_from_slice(&orbit.beside);
    }
}

/// Σ aᵢbᵢ.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The device's motion at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct Kinematics {
    /// Cable displacement at the device, m.
    pub v_c: f64,
    /// Its velocity, m/s.
    pub dv_c: f64,
    /// Stroke u, m.
    pub u: f64,
    /// Stroke velocity, m/s.
    pub du: f64,
}

impl Plant {
    /// The state index with `control_len` controller states.
    pub fn state_index(&self, control_len: usize) -> StateIndex {
        let n = self.cable.len();
        let mass = matches!(self.mount, Mount::Tmd { .. }).then_some(2 * n);
        let passive = 2 * n + if mass.is_some() { 2 } else { 0 };
        let element = passive + self.passive.iter().map(|p| p.kind.states()).sum::<usize>();
        let element_len = self.element.states();
        StateIndex {
            n,
            mass,
            passive,
            element,
            element_len,
            control: element + element_len,
            control_len,
            work: element + element_len + control_len,
        }
    }

    /// The device's motion.
    pub fn kinematics(&self, l: &StateIndex, y: &[f64]) -> Kinematics {
        let n = l.n;
        let v_c = dot(&self.psi_device, &y[..n]);
        let dv_c = dot(&self.psi_device, &y[n..2 * n]);
        let (u, du) = match l.mass {
            Some(m) => (v_c - y[m], dv_c - y[m + 1]),
            None => (v_c, dv_c),
        };
        Kinematics { v_c, dv_c, u, du }
    }

    /// The load at t, N.
    pub fn load_at(&self, t: f64) -> f64 {
        match &self.load {
            Load::None => 0.0,
            Load::Point { force, .. } | Load::Uniform { force } => force.at(t),
        }
    }

    /// The rates of everything but the controller's states, with the element force
    /// `element_force` (N, the element's own or an actuator's) and the coil at `current_a`.
    #[allow(clippy::too_many_arguments)] // the right-hand side's inputs, each used once
    pub fn rates(
        &self,
        l: &StateIndex,
        t: f64,
        y: &[f64],
        k: &Kinematics,
        element_force: f64,
        current_a: f64,
        d: &mut [f64],
    ) {
        let n = l.n;
        let device_force = match (self.mount, l.mass) {
            (
                Mount::Tmd {
                    mass_kg,
                    stiffness_n_per_m,
                },
                Some(m),
            ) => {
                let f = stiffness_n_per_m * k.u + element_force;
                d[m] = y[m + 1];
                d[m + 1] = f / mass_kg;
                f
            }
            _ => element_force,
        };
        let p = self.load_at(t);
        let a = self.damping_rate;
        let mut cable_loss = 0.0;
        let mut load_power = 0.0;
        for j in 0..n {
            let w = self.cable.omega[j];
            let (q, dq) = (y[j], y[n + j]);
            d[j] = dq;
            d[n + j] =
                -a * dq - w * w * q - self.psi_device[j] * device_force + self.psi_load[j] * p;
            cable_loss += a * dq * dq;
            load_power += self.psi_load[j] * dq;
        }
        let passive_loss = self.add_passive(n, l.passive, y, d);
        let e = l.element;
        if l.element_len > 0 {
            let (z, out) = (&y[e..e + l.element_len], &mut d[e..e + l.element_len]);
            self.element.rates(k.u, k.du, z, current_a, out);
        }
        d[l.work] = p * load_power;
        d[l.work + 1] = element_force * k.du;
        d[l.work + 2] = cable_loss;
        d[l.work + 3] = passive_loss;
    }

    /// Adds the other devices' forces on the cable to the rates `d` of η̇ and sets their
    /// states' rates (the states from index `first` of `y`); the power their dashpots
    /// dissipate, W. Linear in `y` but for the power.
    fn add_passive(&self, n: usize, first: usize, y: &[f64], d: &mut [f64]) -> f64 {
        let mut loss = 0.0;
        let mut at = first;
        for dev in &self.passive {
            let k = dev.kind.states();
            let v = dot(&dev.psi, &y[..n]);
            let dv = dot(&dev.psi, &y[n..2 * n]);
            let (f, power) = dev.kind.force(v, dv, &y[at..at + k], &mut d[at..at + k]);
            for j in 0..n {
                d[n + j] -= dev.psi[j] * f;
            }
            loss += power;
            at += k;
        }
        loss
    }

    /// The mechanical energy: the cable's kinetic and strain energy, the mass's kinetic
    /// energy and the spring's, and what the other devices store, J.
    pub fn energy(&self, l: &StateIndex, y: &[f64]) -> f64 {
        let n = l.n;
        let mut e = 0.0;
        for j in 0..n {
            let w = self.cable.omega[j];
            e += 0.5 * (y[n + j] * y[n + j] + w * w * y[j] * y[j]);
        }
        if let (
            Mount::Tmd {
                mass_kg,
                stiffness_n_per_m,
            },
            Some(m),
        ) = (self.mount, l.mass)
        {
            let k = self.kinematics(l, y);
            e += 0.5 * mass_kg * y[m + 1] * y[m + 1] + 0.5 * stiffness_n_per_m * k.u * k.u;
        }
        let mut at = l.passive;
        for dev in &self.passive {
            let k = dev.kind.states();
            e += dev.kind.energy(dot(&dev.psi, &y[..n]), &y[at..at + k]);
            at += k;
        }
        e
    }

    /// The linear state matrix with the element a dashpot C (N·s/m) and a spring K_e in
    /// parallel (over η, η̇, then y, ẏ for a TMD, then the other devices' states), and the
    /// input column of an element force.
    pub fn linear(&self, coef: f64, spring: f64) -> (DMatrix<f64>, Vec<f64>) {
        let n = self.cable.len();
        let tmd = matches!(self.mount, Mount::Tmd { .. });
        let first = 2 * n + if tmd { 2 } else { 0 };
        let dim = first + self.passive.iter().map(|p| p.kind.states()).sum::<usize>();
        let mut a = DMatrix::zeros(dim, dim);
        let mut b = vec![0.0; dim];
        let psi = &self.psi_device;
        for j in 0..n {
            let w = self.cable.omega[j];
            a[(j, n + j)] = 1.0;
            a[(n + j, j)] = -w * w;
            a[(n + j, n + j)] = -self.damping_rate;
        }
        let (k_total, m) = match self.mount {
            Mount::Tmd {
                mass_kg,
                stiffness_n_per_m,
            } => (stiffness_n_per_m + spring, mass_kg),
            Mount::Grounded => (spring, f64::INFINITY),
        };
        // Device force F = k_total·u + C·u̇ (+ the input f), u = ψᵀη − y.
        for i in 0..n {
            for j in 0..n {
                a[(n + i, j)] -= psi[i] * k_total * psi[j];
                a[(n + i, n + j)] -= psi[i] * coef * psi[j];
            }
            b[n + i] = -psi[i];
        }
        if tmd {
            let (y, dy) = (2 * n, 2 * n + 1);
            a[(y, dy)] = 1.0;
            for j in 0..n {
                a[(n + j, y)] += psi[j] * k_total;
                a[(n + j, dy)] += psi[j] * coef;
                a[(dy, j)] = k_total * psi[j] / m;
                a[(dy, n + j)] = coef * psi[j] / m;
            }
            a[(dy, y)] = -k_total / m;
            a[(dy, dy)] = -coef / m;
            b[dy] = 1.0 / m;
        }
        // The other devices, column by column (their part of the rates is linear).
        let mut x = vec![0.0; dim];
        let mut column = vec![0.0; dim];
        for k in 0..dim {
            x[k] = 1.0;
            column.iter_mut().for_each(|c| *c = 0.0);
            self.add_passive(n, first, &x, &mut column);
            for (i, c) in column.iter().enumerate() {
                a[(i, k)] += c;
            }
            x[k] = 0.0;
        }
        (a, b)
    }
}
