//! Time-domain simulation of a cable with its damper (docs/model.md §12): the Galerkin model
//! ([`model`]), the device and the MR element as force laws ([`plant`]), an adaptive
//! Dormand–Prince integrator ([`integrate`]), and the control laws that set the coil current
//! ([`control`], with the LQG design of [`lqg`]). [`run`] simulates one law on one excitation;
//! a comparison runs several laws on the same excitation and seed.

pub use crate::model::limits::MAX_SIM_STEPS as MAX_STEPS;

pub mod control;
pub mod integrate;
pub mod lqg;
pub mod metrics;
pub mod plan;
pub mod plant;
mod predict;

pub use control::{Control, Law};
pub use lqg::Lqg;
pub use metrics::{BatchPoint, DecayPoint, Run};
pub use predict::{Predicted, predicted};

use crate::case::Case;
use crate::design::physical;
use crate::design::{Design, nominal_scenario, scenarios};
use crate::model::modal_cable::CableTd;
use crate::model::mr::MrModel;
use crate::roots::solve_modes;
use integrate::{Tolerance, integrate};
use nalgebra::{Complex, DMatrix, DVector};
use plant::{Element, Load, Mount, Plant, Signal, StateIndex};

/// Why a simulation cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The case has no physical cable.
    #[error("simulate needs a physical cable (length_m, mass_per_m, tension_n, diameter_m)")]
    NotPhysical,
    /// Bending is not modelled in the time domain.
    #[error(
        "simulate models the cable without bending stiffness: remove flexural_rigidity_n_m2/bending_xi from [cable]"
    )]
    Bending,
    /// A mode the excitation names does not exist in the linear design.
    #[error("mode {0} of the design was not found by the root finder")]
    NoMode(usize),
    /// A release from the nonlinear mode that has none.
    #[error("--release nonlinear-mode: {0}")]
    NoNonlinearMode(String),
    /// The integrator failed.
    #[error(transparent)]
    Integrate(#[from] integrate::IntegrateError),
    /// The LQG design failed.
    #[error(transparent)]
    Riccati(#[from] lqg::RiccatiError),
    /// Another device's dashpot is too stiff for the explicit integrator over the duration.
    #[error(
        "the device at {position_m:.3} m relaxes the cable at {rate:.3e} 1/s: the explicit integrator would need about {steps:.1e} steps for {duration_s} s (at most {MAX_STEPS:.0e}); a shorter --duration-s, or a softer dashpot or support"
    )]
    TooStiffBeside {
        /// Its distance from the anchorage, m.
        position_m: f64,
        /// Its relaxation rate, 1/s.
        rate: f64,
        /// The steps it needs.
        steps: f64,
        /// The duration, s.
        duration_s: f64,
    },
    /// The element's dashpot is too stiff for the explicit integrator over the duration.
    #[error(
        "the element's viscous coefficient {coef:.3e} N·s/m relaxes the cable at the device at {rate:.3e} 1/s: the explicit integrator would need about {steps:.1e} steps for {duration_s} s (at most {MAX_STEPS:.0e}); use a coefficient below {largest:.3e} N·s/m (a dashpot that stiff pins the cable at the device: model it as a support) or a shorter --duration-s"
    )]
    TooStiff {
        /// The coefficient, N·s/m.
        coef: f64,
        /// Its rate C·(Σψ_j² + 1/M), 1/s.
        rate: f64,
        /// The steps it needs.
        steps: f64,
        /// The duration, s.
        duration_s: f64,
        /// The largest coefficient that fits, N·s/m.
        largest: f64,
    },
}

/// Which mode a free decay starts on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Release {
    /// The linear design's mode (the element a dashpot: the design's, or a viscous element's
    /// own coefficient).
    #[default]
    LinearMode,
    /// The element's damped nonlinear mode at the release amplitude (docs/model.md §11.4: a
    /// friction or Bouc–Wen element, no other devices beside, mode 1), at the passive law's
    /// current: the decay then starts without the free motion of the cable's other modes
    /// that a release from the linear mode leaves.
    NonlinearMode,
}

/// How the cable is excited.
#[derive(Clone, Debug, PartialEq)]
pub enum Excitation {
    /// Released from mode `mode` at antinode amplitude `amplitude_m`: the linear design's
    /// mode, or the element's damped nonlinear mode ([`Release`]).
    FreeDecay {
        /// Cable mode.
        mode: usize,
        /// Antinode amplitude, m.
        amplitude_m: f64,
        /// Which mode it starts on.
        from: Release,
    },
    /// F·sin(2πf·t) at a point (ξ), or spread uniformly (None).
    Harmonic {
        /// F, N.
        force_n: f64,
        /// f, Hz.
        freq_hz: f64,
        /// ξ of the point force.
        at: Option<f64>,
    },
    /// A stepped sine: F·sin at `steps` frequencies from `from_hz` to `to_hz` (evenly
    /// spaced), each held for an equal share of the duration, at ξ or uniform (None).
    SteppedSine {
        /// F, N.
        force_n: f64,
        /// First frequency, Hz.
        from_hz: f64,
        /// Last frequency, Hz.
        to_hz: f64,
        /// Frequencies (at least 2).
        steps: usize,
        /// ξ of the point force.
        at: Option<f64>,
    },
    /// Seeded Gaussian white noise of RMS `force_n`, band-limited to `band_hz` (samples at
    /// 2·band, linearly interpolated), at ξ.
    WhiteNoise {
        /// RMS force, N.
        force_n: f64,
        /// Bandwidth, Hz.
        band_hz: f64,
        /// ξ.
        at: f64,
        /// The seed.
        seed: u64,
    },
}

impl Excitation {
    /// "free-decay", "harmonic" or "white-noise".
    pub fn key(&self) -> &'static str {
        match self {
            Excitation::FreeDecay { .. } => "free-decay",
            Excitation::Harmonic { .. } => "harmonic",
            Excitation::SteppedSine { .. } => "stepped-sine",
            Excitation::WhiteNoise { .. } => "white-noise",
        }
    }
}

/// What a simulation needs beyond the design.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// Sines of the Galerkin model.
    pub sines: usize,
    /// ζ of the bare cable's first mode (mass-proportional damping).
    pub cable_damping_ratio: f64,
    /// The MR element (None: a dashpot with the design's coefficient).
    pub element: Option<MrModel>,
    /// Bingham's pre-yield displacement at the yield force of `top_current_a`, m.
    pub pre_yield_m: f64,
    /// The highest coil current any law of the run commands, A: the friction slider's
    /// stiffness is the element's at it, whatever the law commands ([`plant::Element`]).
    pub top_current_a: f64,
    /// The excitation.
    pub excitation: Excitation,
    /// Duration, s.
    pub duration_s: f64,
    /// Output samples per second.
    pub sample_hz: f64,
    /// The accelerometers of the LQG filter (ξ).
    pub sensors: Vec<f64>,
    /// The LQR force weight R, m/N (the cost ∫ E_cable + R·f²).
    pub lqr_weight: f64,
    /// Keep the time histories.
    pub histories: bool,
    /// The other devices of a list beside the design's (none for one device).
    pub beside: Beside,
}

/// The devices of a list beside the one that carries the element (the design's), linear as
/// designed, and the list's mode to release from: its root, which the design's one device
/// alone does not have.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Beside {
    /// Each device's ξ and its linear part.
    pub devices: Vec<(f64, plant::PassiveKind)>,
    /// The whole list's eigenvalue S (nondimensional, s/ω0) of the released cable mode
    /// (None: the design's own).
    pub release_root: Option<crate::model::Complex<f64>>,
}

/// The set-up's defaults and rules that do not depend on how a run was asked for.
pub mod defaults {
    use crate::model::CableProperties;
    use crate::model::Complex;

    /// A harmonic load's amplitude, a white noise's RMS force, N.
    pub const FORCE_N: f64 = 100.0;

    /// A stepped sine's number of frequencies.
    pub const STEPS: usize = 21;

    /// ζ of the bare cable's first mode where the case gives no intrinsic damping.
    pub const CABLE_DAMPING_RATIO: f64 = 0.001;

    /// Output samples per second for the fastest frequency in play (Hz): 40 per period, at
    /// least 100.
    pub fn sample_rate(fastest_hz: f64) -> f64 {
        (40.0 * fastest_hz).max(100.0)
    }

    /// Bingham's pre-yield displacement: a thousandth of the cable's diameter, m.
    pub fn pre_yield_m(cable: &CableProperties) -> f64 {
        1e-3 * cable.diameter_m
    }

    /// The LQR force weight R: 0.03·L/T, m/N.
    pub fn lqr_weight(cable: &CableProperties) -> f64 {
        0.03 * cable.length_m / cable.tension_n
    }

    /// The LQG filter's accelerometers: at the device and at mid-span (ξ).
    pub fn sensors(device_position: f64) -> Vec<f64> {
        vec![device_position, 0.5]
    }

    /// A stepped sine's steps of `step_s` seconds each are read over their second half; the
    /// transient of the mode with root `s` (nondimensional, × `omega0` rad/s) must have decayed
    /// by then (e⁻⁴ after four time constants 1/(ζω)). None when it has, else the time each
    /// half lasts and the four time constants it should, s.
    pub fn stepped_transient(s: Complex<f64>, omega0: f64, step_s: f64) -> Option<(f64, f64)> {
        let tau = 1.0 / (-s.re * omega0).max(1e-12);
        let half = 0.5 * step_s;
        (half < 4.0 * tau).then_some((half, 4.0 * tau))
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn a_step_holds_four_time_constants_in_its_second_half() {
            // ζω = 0.01·10 = 0.1/s: τ = 10 s, four of them 40 s.
            let s = Complex::new(-0.01, 1.0);
            assert_eq!(stepped_transient(s, 10.0, 100.0), None);
            assert_eq!(stepped_transient(s, 10.0, 60.0), Some((30.0, 40.0)));
            assert_eq!(sample_rate(1.0), 100.0);
            assert_eq!(sample_rate(10.0), 400.0);
        }
    }
}

/// The explicit method's stability limit on the negative real axis, h·λ (Dormand–Prince 5(4):
/// about 3.3).
const STABLE_STEP: f64 = 3.3;

/// Refuses an element whose dashpot would make the run take more than [`MAX_STEPS`]: its
/// relaxation rate C·(Σψ_j² + 1/M) at the device (ψ mass-normalised, M a TMD's mass), or the
/// cable's own stiffest coordinate, sets the step the explicit integrator can take.
fn check_stiffness(plant: &Plant, top_current_a: f64, duration_s: f64) -> Result<(), SimError> {
    let coef = match plant.element.model.at(top_current_a) {
        crate::model::mr::MrElement::Viscous { coef } => coef,
        crate::model::mr::MrElement::Bingham { c0, .. } => c0,
        crate::model::mr::MrElement::BoucWen { .. } => 0.0,
    };
    let inverse_mass = match plant.mount {
        Mount::Tmd { mass_kg, .. } => 1.0 / mass_kg,
        Mount::Grounded => 0.0,
    };
    let reach: f64 = plant.psi_device.iter().map(|p| p * p).sum::<f64>() + inverse_mass;
    let rate = coef * reach;
    let cable = plant.cable.omega.last().copied().unwrap_or(0.0);
    for d in &plant.passive {
        let beside = d.kind.rate(d.psi.iter().map(|p| p * p).sum());
        let steps = duration_s * beside.max(cable) / STABLE_STEP;
        if steps > MAX_STEPS && beside > cable.max(rate) {
            return Err(SimError::TooStiffBeside {
                position_m: d.position * plant.cable.length_m,
                rate: beside,
                steps,
                duration_s,
            });
        }
    }
    let steps = duration_s * rate.max(cable) / STABLE_STEP;
    if steps > MAX_STEPS && rate > cable {
        return Err(SimError::TooStiff {
            coef,
            rate,
            steps,
            duration_s,
            largest: coef * MAX_STEPS / steps,
        });
    }
    Ok(())
}

/// The plant of a design, ready to integrate.
pub struct PreparedPlant {
    /// The plant.
    pub plant: Plant,
    /// ω0 of the cable, rad/s.
    pub omega0: f64,
    /// The design's dashpot coefficient, N·s/m.
    pub design_coef: f64,
    /// The initial state of the cable and the mass (free decay), else zeros.
    pub initial: Vec<f64>,
    /// Where the decay is read (ξ of the mode's antinode).
    pub antinode: f64,
    /// A free decay: the period of the released mode of the linear design (2π/ω_d, s) and
    /// its antinode amplitude at release (m), the cycle and the scale the decay is read on.
    pub released: Option<(f64, f64)>,
}

/// Builds the plant of `design` on `case` at the nominal tension.
pub fn prepare(case: &Case, design: &Design, setup: &Setup) -> Result<PreparedPlant, SimError> {
    let cable = *case.file.cable.physical().ok_or(SimError::NotPhysical)?;
    if case.file.bending.is_some() {
        return Err(SimError::Bending);
    }
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let built = physical(case, design, nominal).ok_or(SimError::NotPhysical)?;
    let position = design.position;
    let load_at = match setup.excitation {
        Excitation::Harmonic { at: Some(x), .. }
        | Excitation::SteppedSine { at: Some(x), .. }
        | Excitation::WhiteNoise { at: x, .. } => Some(x),
        _ => None,
    };
    let mut points = vec![position];
    points.extend(setup.beside.devices.iter().map(|d| d.0));
    points.extend(load_at);
    let lambda2 = scens[nominal].lambda2;
    let td = CableTd::new(
        cable.length_m,
        cable.mass_per_m,
        cable.tension_n * scens[nominal].factor,
        lambda2,
        setup.sines,
        &points,
    );
    let damping_rate = 2.0 * setup.cable_damping_ratio * td.omega[0];
    let psi_device = td.at(position);
    let (load, psi_load) = load_of(&setup.excitation, &td, setup.duration_s);
    let mount = match (built.mass_kg, built.stiffness_n_per_m) {
        (Some(mass_kg), Some(stiffness_n_per_m)) => Mount::Tmd {
            mass_kg,
            stiffness_n_per_m,
        },
        _ => Mount::Grounded,
    };
    let element = Element::new(
        setup.element.clone().unwrap_or(MrModel::Viscous {
            coef_n_s_per_m: built.damping_n_s_per_m,
        }),
        setup.pre_yield_m,
        setup.top_current_a,
    );
    let omega0 = scens[nominal]
        .omega0_rad_s
        .unwrap_or_else(|| cable.omega0_rad_s());
    let sensors_psi = setup.sensors.iter().map(|&x| td.at(x)).collect();
    let passive = setup
        .beside
        .devices
        .iter()
        .map(|&(position, kind)| plant::Passive {
            position,
            psi: td.at(position),
            kind,
        })
        .collect();
    let plant = Plant {
        passive,
        sensors_psi,
        cable: td,
        damping_rate,
        position,
        psi_device,
        mount,
        element,
        load,
        psi_load,
    };
    check_stiffness(&plant, setup.top_current_a, setup.duration_s)?;
    let Start {
        initial,
        antinode,
        released,
    } = initial_state(
        case,
        design,
        &plant,
        (&scens[nominal], nominal),
        (built.damping_n_s_per_m, omega0),
        &setup.excitation,
        setup.beside.release_root,
    )?;
    Ok(PreparedPlant {
        plant,
        omega0,
        design_coef: built.damping_n_s_per_m,
        initial,
        antinode,
        released,
    })
}

/// The load of `excitation` on the cable model `td` over `duration_s`, and ψ at its point (or
/// the uniform load's shape; zeros for a free decay).
fn load_of(excitation: &Excitation, td: &CableTd, duration_s: f64) -> (Load, Vec<f64>) {
    match excitation {
        Excitation::FreeDecay { .. } => (Load::None, vec![0.0; td.len()]),
        Excitation::Harmonic {
            force_n,
            freq_hz,
            at,
        } => {
            let force = Signal::Harmonic {
                amplitude_n: *force_n,
                omega: std::f64::consts::TAU * freq_hz,
            };
            match at {
                Some(x) => (Load::Point { at: *x, force }, td.at(*x)),
                None => (Load::Uniform { force }, td.uniform.clone()),
            }
        }
        Excitation::SteppedSine {
            force_n,
            from_hz,
            to_hz,
            steps,
            at,
        } => {
            let force = Signal::Stepped {
                amplitude_n: *force_n,
                omegas: (0..*steps)
                    .map(|k| {
                        let f = from_hz + (to_hz - from_hz) * k as f64 / (*steps - 1) as f64;
                        std::f64::consts::TAU * f
                    })
                    .collect(),
                step_s: duration_s / *steps as f64,
            };
            match at {
                Some(x) => (Load::Point { at: *x, force }, td.at(*x)),
                None => (Load::Uniform { force }, td.uniform.clone()),
            }
        }
        Excitation::WhiteNoise {
            force_n,
            band_hz,
            at,
            seed,
        } => {
            let dt = 0.5 / band_hz;
            let count = (duration_s / dt).ceil() as usize + 2;
            let values = gaussian(*seed, count)
                .into_iter()
                .map(|g| g * force_n)
                .collect();
            (
                Load::Point {
                    at: *at,
                    force: Signal::Samples { dt, values },
                },
                td.at(*at),
            )
        }
    }
}

/// The initial state of the cable and a TMD's mass, where the decay is read (ξ), and for a free
/// decay the released mode's period (s) and antinode amplitude (m). `scenario` is the nominal
/// one and its index; `design` the design's dashpot coefficient (N·s/m) and ω0 (rad/s).
fn initial_state(
    case: &Case,
    design: &Design,
    plant: &Plant,
    (scenario, nominal): (&crate::design::Scenario, usize),
    (design_coef, omega0): (f64, f64),
    excitation: &Excitation,
    release_root: Option<crate::model::Complex<f64>>,
) -> Result<Start, SimError> {
    let (initial, antinode, released) = match *excitation {
        Excitation::FreeDecay {
            mode, amplitude_m, ..
        } => {
            // Released from the mode of the system simulated where its element is linear (a
            // dashpot of another coefficient than the design's: the design's mode would start
            // the element with a relative velocity its own mode does not have, and a stiff
            // dashpot would report C·u̇(0) as its force), else from the linear design's.
            let (released_design, coef) = match &plant.element.model {
                MrModel::Viscous { coef_n_s_per_m } => (
                    with_coefficient(design, design_coef, *coef_n_s_per_m),
                    *coef_n_s_per_m,
                ),
                _ => (design.clone(), design_coef),
            };
            let s = match release_root {
                Some(s) => s,
                None => {
                    let sys = released_design.system(scenario, nominal);
                    solve_modes(&sys, case.file.modes.max(mode))
                        .cable(mode)
                        .and_then(|m| m.s)
                        .ok_or(SimError::NoMode(mode))?
                }
            };
            let (initial, antinode) = mode_state(plant, coef, s * omega0, amplitude_m);
            let period = std::f64::consts::TAU / (s.im * omega0);
            (initial, antinode, Some((period, amplitude_m)))
        }
        _ => (vec![0.0; plant.linear(0.0, 0.0).0.nrows()], 0.5, None),
    };
    Ok(Start {
        initial,
        antinode,
        released,
    })
}

/// Where a run starts: the state of the cable and a TMD's mass, where the decay is read (ξ),
/// and for a free decay the released mode's (period s, antinode amplitude m).
struct Start {
    initial: Vec<f64>,
    antinode: f64,
    released: Option<(f64, f64)>,
}

/// `design` with its dashpot's physical coefficient changed from `from` to `to` (N·s/m): η
/// or ξ_v scaled by to/from, both proportional to the coefficient.
fn with_coefficient(design: &Design, from: f64, to: f64) -> Design {
    if from.is_nan() || from <= 0.0 || to == from {
        return design.clone();
    }
    let k = to / from;
    let device = match &design.device {
        crate::design::DeviceDesign::Tmd {
            mass_ratio,
            freq_ratio,
            damping_ratio,
        } => crate::design::DeviceDesign::Tmd {
            mass_ratio: *mass_ratio,
            freq_ratio: *freq_ratio,
            damping_ratio: damping_ratio.iter().map(|e| e * k).collect(),
        },
        crate::design::DeviceDesign::Viscous { viscous_coef } => {
            crate::design::DeviceDesign::Viscous {
                viscous_coef: viscous_coef * k,
            }
        }
    };
    Design {
        position: design.position,
        device,
    }
}

/// The linear design's mode at eigenvalue ≈ `s` (rad/s) as a real initial state whose cable
/// antinode amplitude is `amplitude`, by inverse iteration on the state matrix; and the
/// antinode's ξ.
fn mode_state(
    plant: &Plant,
    coef: f64,
    s: crate::model::Complex<f64>,
    amplitude: f64,
) -> (Vec<f64>, f64) {
    let (a, _) = plant.linear(coef, 0.0);
    let dim = a.nrows();
    let sigma = Complex::new(s.re, s.im);
    let shifted = DMatrix::<Complex<f64>>::from_fn(dim, dim, |i, j| {
        Complex::new(a[(i, j)], 0.0)
            - if i == j {
                sigma
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = shifted.lu();
    let mut x = DVector::<Complex<f64>>::from_element(dim, Complex::new(1.0, 0.0));
    for _ in 0..6 {
        if let Some(next) = lu.solve(&x) {
            let norm = next.norm();
            x = next / Complex::new(norm, 0.0);
        }
    }
    let n = plant.cable.len();
    let stations = 400;
    let (mut best_xi, mut best) = (0.5, Complex::new(0.0, 0.0));
    for i in 1..stations {
        let xi = i as f64 / stations as f64;
        let psi = plant.cable.at(xi);
        let v: Complex<f64> = (0..n).map(|j| x[j] * psi[j]).sum();
        if v.norm() > best.norm() {
            (best_xi, best) = (xi, v);
        }
    }
    let rotate = best.conj() / Complex::new(best.norm() * best.norm(), 0.0) * amplitude;
    ((0..dim).map(|i| (x[i] * rotate).re).collect(), best_xi)
}

/// `count` standard normal samples from `seed` (SplitMix64 and Box–Muller).
pub(crate) fn gaussian(seed: u64, count: usize) -> Vec<f64> {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let (u1, u2) = (next(), next());
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
        .collect()
}

/// Simulates `law` on the prepared plant.
pub fn run(prep: &PreparedPlant, setup: &Setup, law: &Law) -> Result<Run, SimError> {
    let plant = &prep.plant;
    let states: StateIndex = plant.state_index(law.states());
    let mut y0 = vec![0.0; states.len()];
    y0[..prep.initial.len()].copy_from_slice(&prep.initial);
    let rest = plant.element.rest(law.initial_current());
    y0[states.element..states.element + states.element_len].copy_from_slice(&rest);
    let mut released = prep.released;
    let mut preloaded_j = 0.0;
    if let Excitation::FreeDecay {
        mode,
        amplitude_m,
        from: Release::NonlinearMode,
    } = setup.excitation
    {
        let (orbit, period) = predict::nonlinear_release(prep, law, mode, amplitude_m)?;
        states.start_on(&mut y0, &orbit);
        released = Some((period, amplitude_m));
        let k = plant.kinematics(&states, &y0);
        preloaded_j = plant
            .element
            .stored_energy(k.u, &orbit.element, law.initial_current());
    }
    let samples: Vec<f64> = {
        let dt = 1.0 / setup.sample_hz;
        let count = (setup.duration_s * setup.sample_hz).round().max(1.0) as usize;
        (1..=count).map(|i| i as f64 * dt).collect()
    };
    let mut rec = metrics::Recorder::new(plant, prep.antinode, released, setup.histories);
    rec.preloaded_j = preloaded_j;
    rec.record(
        plant,
        &states,
        law,
        0.0,
        &y0,
        law.decide(plant, &states, &y0),
    );
    let e0 = plant.energy(&states, &y0);
    let tol = Tolerance {
        rtol: 1e-7,
        atol: 1e-10,
        max_steps: MAX_STEPS as usize,
    };
    let h0 = 0.01 / plant.cable.omega.last().copied().unwrap_or(1.0);
    let held = std::cell::Cell::new(law.decide(plant, &states, &y0));
    let mut rates = |t: f64, y: &[f64], d: &mut [f64]| {
        let k = plant.kinematics(&states, y);
        let current = held.get();
        let force = law.held_force(plant, &states, y, &k, current);
        plant.rates(&states, t, y, &k, force, current, d);
        law.rates(plant, &states, y, force, d);
    };
    let element = states.element..states.element + states.element_len;
    let stats = integrate(&mut rates, 0.0, &y0, &samples, h0, tol, |t, y| {
        rec.record(plant, &states, law, t, y, held.get());
        let next = law.decide(plant, &states, y);
        if next != held.get() {
            plant.element.command(&mut y[element.clone()], next);
        }
        held.set(next);
    })?;
    Ok(rec.finish(plant, &states, law, e0, stats))
}

/// Cable coordinates the LQG controller models (the lowest; the stiff static-shape
/// remainders and the higher sines are left to the plant, as in a reduced-order controller).
pub const CONTROL_COORDINATES: usize = 6;

/// The LQG controller of the prepared plant, on the reduced model of the lowest
/// [`CONTROL_COORDINATES`] cable coordinates (and a TMD's mass): the LQR on their energy with
/// force weight R = `setup.lqr_weight`, the Kalman filter on the accelerometers with process
/// noise entering where the load does (at mid-span for a free decay) and sensor noise of 10 %
/// of the acceleration a unit load there gives.
pub fn lqg_for(prep: &PreparedPlant, setup: &Setup) -> Result<lqg::Lqg, SimError> {
    let p = &prep.plant;
    let (full_a, full_b) = p.linear(0.0, 0.0);
    let n = p.cable.len();
    let k = CONTROL_COORDINATES.min(n);
    let mut idx: Vec<usize> = (0..k).chain(n..n + k).collect();
    if full_a.nrows() > 2 * n {
        idx.extend([2 * n, 2 * n + 1]);
    }
    let dim = idx.len();
    let a = DMatrix::from_fn(dim, dim, |i, j| full_a[(idx[i], idx[j])]);
    let b = DVector::from_fn(dim, |i, _| full_b[idx[i]]);
    let mut q = DMatrix::zeros(dim, dim);
    for j in 0..k {
        q[(j, j)] = p.cable.omega[j] * p.cable.omega[j];
        q[(k + j, k + j)] = 1.0;
    }
    let sensors = p.sensors_psi.len();
    // Accelerations ψ_s·η̈ of the modelled coordinates (rows k..2k of A and b).
    let c = DMatrix::from_fn(sensors, dim, |s, j| {
        (0..k)
            .map(|i| p.sensors_psi[s][i] * a[(k + i, j)])
            .sum::<f64>()
    });
    let d = DVector::from_fn(sensors, |s, _| {
        (0..k).map(|i| p.sensors_psi[s][i] * b[k + i]).sum::<f64>()
    });
    let entry = if p.psi_load.iter().any(|v| *v != 0.0) {
        p.psi_load.clone()
    } else {
        p.cable.at(0.5)
    };
    let g = DVector::from_fn(dim, |i, _| {
        if (k..2 * k).contains(&i) {
            entry[i - k]
        } else {
            0.0
        }
    });
    let unit = (0..sensors)
        .map(|s| {
            (0..k)
                .map(|i| p.sensors_psi[s][i] * entry[i])
                .sum::<f64>()
                .powi(2)
        })
        .sum::<f64>()
        .max(1e-300);
    let v = 1e-2 * unit / sensors.max(1) as f64;
    let mut lqg = lqg::design(a, b, &q, setup.lqr_weight, c, d, &g, 1.0, v)?;
    lqg.coordinates = idx;
    Ok(lqg)
}

/// The ideal actuator's gain: the full-state LQR of the whole model (every Galerkin
/// coordinate and the TMD mass) on the cable energy Σ ω_j²η_j² + η̇_j² with force weight R,
/// acting on the true state (the bound semi-active control is measured against; a
/// reduced-order gain on an estimate would excite the unmodelled coordinates).
pub fn active_gain(prep: &PreparedPlant, setup: &Setup) -> Result<lqg::Lqg, SimError> {
    let p = &prep.plant;
    let (a, b) = p.linear(0.0, 0.0);
    let n = p.cable.len();
    let dim = a.nrows();
    // In the energy coordinates x' = (ω_j·η_j, η̇_j, y, ẏ) the weight is the identity and the
    // Hamiltonian far better conditioned (the static shapes' ω are 10³ times mode 1's);
    // the gain on x is K'·T.
    let scale: Vec<f64> = (0..dim)
        .map(|i| if i < n { p.cable.omega[i] } else { 1.0 })
        .collect();
    let a_s = DMatrix::from_fn(dim, dim, |i, j| scale[i] * a[(i, j)] / scale[j]);
    let b_s = DVector::from_fn(dim, |i, _| scale[i] * b[i]);
    let mut q = DMatrix::zeros(dim, dim);
    for j in 0..2 * n {
        q[(j, j)] = 1.0;
    }
    let mut gain = lqg::state_feedback(&a_s, &b_s, &q, setup.lqr_weight)?;
    for (k, t) in gain.gain.iter_mut().zip(&scale) {
        *k *= t;
    }
    Ok(gain)
}
