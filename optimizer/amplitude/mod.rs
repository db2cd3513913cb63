//! Damping against cable amplitude by equivalent linearisation (docs/model.md §11).
//!
//! A nonlinear MR element is replaced, mode by mode, by the viscous coefficient C_eq(X, ω)
//! (and stiffness K_eq) its first harmonic gives at the stroke amplitude X and frequency ω
//! of that mode. X itself follows from the mode the linear system with C_eq has: at antinode
//! amplitude A, X = A·|v(x_d)|/|v|_max·|1 − β(S)| (a TMD) or A·|v(x_d)|/|v|_max (an element
//! to ground). The modal damping at A is the fixed point C = C_eq(X(C), ω(C)).
//!
//! The linear part does not depend on A or on the element: [`linear_curve`] solves mode n
//! with the verified root finder once per coefficient on a log grid, and every amplitude and
//! current then only evaluates C_eq along the curve ([`fixed_point`]). The crossing is polished
//! by regula falsi in ln C with Newton on the characteristic function from the bracketing
//! roots, the element's stiffness K_eq iterated in an outer loop, and the answer checked
//! against the verified root finder's mode n.

pub mod periodic;

use crate::model::characteristic::{CableModel, CharValue, Characteristic, Closed};
use crate::model::complex::Complex;
use crate::model::device::Device;
use crate::model::forced::{device_motions, device_participation};
use crate::model::mr::{FirstHarmonic, MrElement, Tabulated};
use crate::model::network::Network;
use crate::model::system::System;
use crate::roots::{Deflation, Labelled, Modal, NewtonOptions, newton, solve_modes};
use rayon::prelude::*;

/// The linear system of the design with the element replaced by a dashpot C (N·s/m) and a
/// spring K (N/m) in parallel with it.
pub trait LinearFamily: Sync {
    /// The system at (C, K).
    fn system(&self, coef_n_s_per_m: f64, stiffness_n_per_m: f64) -> FamilySystem;
    /// Whether the element drives a TMD's mass (the stroke is the relative motion).
    fn relative(&self) -> bool;
    /// ω0 of the scenario, rad/s.
    fn omega0(&self) -> f64;
    /// Cable modes the root finder solves (at least the mode studied).
    fn modes(&self) -> usize;
}

/// A member of a [`LinearFamily`]: the element's device alone on the cable (its closed form),
/// or the element's device among the others of a device list (the transfer-matrix function of
/// docs/model.md §9), the element's device the one of index `element`.
#[derive(Clone, Debug)]
pub enum FamilySystem {
    /// One device.
    Closed(Closed<f64>),
    /// A device list.
    List {
        /// The cable and every device.
        system: System,
        /// Index of the element's device.
        element: usize,
    },
}

impl From<Closed<f64>> for FamilySystem {
    fn from(c: Closed<f64>) -> Self {
        FamilySystem::Closed(c)
    }
}

impl Characteristic<f64> for FamilySystem {
    fn characteristic(&self, s: Complex<f64>) -> CharValue<f64> {
        match self {
            FamilySystem::Closed(c) => c.characteristic(s),
            FamilySystem::List { system, .. } => system.characteristic(s),
        }
    }
}

impl Modal for FamilySystem {
    fn zero_multiplicity(&self) -> u32 {
        match self {
            FamilySystem::Closed(c) => Modal::zero_multiplicity(c),
            FamilySystem::List { system, .. } => Modal::zero_multiplicity(system),
        }
    }
    fn own_roots(&self) -> Vec<Complex<f64>> {
        match self {
            FamilySystem::Closed(c) => Modal::own_roots(c),
            FamilySystem::List { system, .. } => Modal::own_roots(system),
        }
    }
    fn far_field_radius(&self) -> f64 {
        match self {
            FamilySystem::Closed(c) => Modal::far_field_radius(c),
            FamilySystem::List { system, .. } => Modal::far_field_radius(system),
        }
    }
    fn static_coupled_frequency(&self) -> Option<f64> {
        match self {
            FamilySystem::Closed(c) => c.static_coupled_frequency(),
            FamilySystem::List { system, .. } => system.static_coupled_frequency(),
        }
    }
    fn cable_model(&self) -> CableModel<f64> {
        match self {
            FamilySystem::Closed(c) => c.cable_model(),
            FamilySystem::List { system, .. } => system.cable_model(),
        }
    }
    fn label(&self, roots: &[Complex<f64>], real: &[f64]) -> Labelled {
        match self {
            FamilySystem::Closed(c) => c.label(roots, real),
            FamilySystem::List { system, .. } => system.label(roots, real),
        }
    }
    fn amplitude_ratio(&self, s: Complex<f64>, device: Option<usize>) -> Option<f64> {
        match self {
            FamilySystem::Closed(c) => Modal::amplitude_ratio(c, s, device),
            FamilySystem::List { system, .. } => Modal::amplitude_ratio(system, s, device),
        }
    }
}

/// A device list's element device in one scenario among the others as designed
/// ([`FamilySystem::List`]): the element's device is `element`'s, in physical units, the
/// others are the scenario's system's.
pub struct ListFamily {
    /// The element's device alone (its mass, spring, the cable's scales).
    pub element: PhysicalFamily,
    /// The design's system in this scenario (the element's device at its design; its
    /// intrinsic damping is not taken).
    pub system: System,
    /// The element's device's index in the list.
    pub index: usize,
}

impl LinearFamily for ListFamily {
    fn system(&self, c: f64, k: f64) -> FamilySystem {
        let network = self
            .element
            .device(c, k)
            .network()
            .expect("a TMD or an element to ground is a network");
        let mut devices: Vec<(usize, f64, Network)> = self
            .system
            .devices
            .iter()
            .map(|d| (d.index, d.position, d.network.clone()))
            .collect();
        devices.sort_by_key(|d| d.0);
        let devices = devices
            .into_iter()
            .map(|(i, r, n)| (r, if i == self.index { network.clone() } else { n }))
            .collect();
        // The cable's own damping is left out, as one device's family leaves it out (the
        // study's ζ is the devices'; the nonlinear mode's modal cable has none either).
        let system = System::new(self.system.lambda2, 0.0, devices)
            .and_then(|s| match self.system.bending {
                Some((xi, ends)) => s.with_bending(xi, ends),
                None => Ok(s),
            })
            .expect("the design's system with the element's device changed is a system");
        FamilySystem::List {
            system,
            element: self.index,
        }
    }
    fn relative(&self) -> bool {
        self.element.relative()
    }
    fn omega0(&self) -> f64 {
        self.element.omega0
    }
    fn modes(&self) -> usize {
        self.element.modes
    }
}

/// A physical design's linear device in one scenario, the element a dashpot C and a spring
/// K: a TMD's mass and spring (`tmd`), or an element to ground.
pub struct PhysicalFamily {
    /// The cable model.
    pub model: CableModel<f64>,
    /// ξ of the device.
    pub position: f64,
    /// kg/m.
    pub mass_per_m: f64,
    /// m.
    pub length_m: f64,
    /// N.
    pub tension_n: f64,
    /// rad/s.
    pub omega0: f64,
    /// (M kg, K N/m) of a TMD.
    pub tmd: Option<(f64, f64)>,
    /// Cable modes solved.
    pub modes: usize,
}

impl PhysicalFamily {
    /// The element's device with the element a dashpot C (N·s/m) beside a spring K (N/m).
    pub fn device(&self, c: f64, k: f64) -> Device<f64> {
        match self.tmd {
            Some((mass, spring)) => {
                let wd = ((spring + k).max(1e-12 * spring) / mass).sqrt();
                Device::Tmd {
                    mass_ratio: mass / (self.mass_per_m * self.length_m),
                    freq_ratio: wd / self.omega0,
                    damping_ratio: c / (2.0 * mass * wd),
                }
            }
            None => {
                let coef = c / (2.0 * self.mass_per_m * self.length_m * self.omega0);
                if k == 0.0 {
                    Device::Viscous { coef }
                } else {
                    Device::SpringDashpot {
                        stiffness: k * self.length_m / self.tension_n,
                        coef,
                    }
                }
            }
        }
    }
}

impl LinearFamily for PhysicalFamily {
    fn system(&self, c: f64, k: f64) -> FamilySystem {
        Closed::new(self.model, self.device(c, k), self.position).into()
    }
    fn relative(&self) -> bool {
        self.tmd.is_some()
    }
    fn omega0(&self) -> f64 {
        self.omega0
    }
    fn modes(&self) -> usize {
        self.modes
    }
}

/// Mode n of the linear system at one coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// C, N·s/m.
    pub coef: f64,
    /// The root S.
    pub s: Complex<f64>,
    /// Stroke amplitude per unit antinode amplitude.
    pub stroke_per_m: f64,
}

/// Mode n of the linear system along a log grid of C.
#[derive(Clone, Debug)]
pub struct LinearCurve {
    /// The cable mode.
    pub mode: usize,
    /// Grid points where the verified solver found the mode, C increasing.
    pub points: Vec<CurvePoint>,
}

/// Grid points per decade of C.
pub const CURVE_PER_DECADE: usize = 8;

/// The curve of cable mode `mode` for C from `lo` to `hi` (N·s/m, log grid).
pub fn linear_curve(family: &dyn LinearFamily, mode: usize, lo: f64, hi: f64) -> LinearCurve {
    let decades = (hi / lo).log10();
    let n = (decades * CURVE_PER_DECADE as f64).ceil().max(2.0) as usize;
    let coefs: Vec<f64> = (0..=n)
        .map(|i| lo * (hi / lo).powf(i as f64 / n as f64))
        .collect();
    let points = coefs
        .par_iter()
        .filter_map(|&coef| {
            let sys = family.system(coef, 0.0);
            let spectrum = solve_modes(&sys, mode);
            let s = spectrum.cable(mode)?.s?;
            Some(CurvePoint {
                coef,
                s,
                stroke_per_m: stroke_per_m(family, &sys, s),
            })
        })
        .collect();
    LinearCurve { mode, points }
}

fn stroke_per_m(family: &dyn LinearFamily, sys: &FamilySystem, s: Complex<f64>) -> f64 {
    match sys {
        FamilySystem::Closed(sys) => {
            let at_device = device_participation(sys, s);
            match sys.device.amplitude_ratio(s) {
                Some(beta) if family.relative() => (Complex::one() - beta).abs() * at_device,
                _ => at_device,
            }
        }
        FamilySystem::List { system, element } => device_motions(system, s)
            .iter()
            .find(|m| m.index == *element)
            .map_or(0.0, |m| {
                if family.relative() {
                    m.stroke
                } else {
                    m.participation
                }
            }),
    }
}

/// How a fixed point ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FixedPointStatus {
    /// Converged, and the root is the verified solver's mode n.
    Converged,
    /// The element's coefficient exceeds every coefficient of the curve: it does not slide,
    /// and the mode has the damping of the locked device (the curve's last point).
    Locked,
    /// The iteration did not converge (the value is the last iterate, not a result).
    NotConverged,
    /// Converged to a root the verified solver does not call mode n.
    NotVerified,
}

/// Mode n at one cable amplitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmplitudePoint {
    /// Antinode amplitude A, m.
    pub amplitude_m: f64,
    /// The status.
    pub status: FixedPointStatus,
    /// ζ of the mode (None when not converged).
    pub zeta: Option<f64>,
    /// The equivalent coefficient C_eq, N·s/m.
    pub coef_n_s_per_m: f64,
    /// The equivalent stiffness K_eq, N/m.
    pub stiffness_n_per_m: f64,
    /// The stroke amplitude X, m.
    pub stroke_m: f64,
    /// The mode's frequency Im S·ω0, rad/s.
    pub omega_rad_s: f64,
    /// Fixed points on the curve (more than one: the lowest C is taken).
    pub crossings: usize,
}

/// The exact evaluation of the fixed-point residual at (ln C, K).
struct Probe<'a> {
    family: &'a dyn LinearFamily,
    element: &'a dyn FirstHarmonic,
    amplitude: f64,
    mode: usize,
}

struct Eval {
    s: Complex<f64>,
    stroke: f64,
    omega: f64,
    residual: f64,
    stiffness: f64,
}

impl Probe<'_> {
    fn eval(&self, ln_c: f64, k: f64, seed: Complex<f64>) -> Option<Eval> {
        let sys = self.family.system(ln_c.exp(), k);
        let out = newton(&sys, seed, &Deflation::none(), &NewtonOptions::reference());
        if !out.converged || (out.s - seed).abs() > 0.2 * seed.abs().max(1.0) {
            return None;
        }
        let stroke = self.amplitude * stroke_per_m(self.family, &sys, out.s);
        let omega = out.s.im * self.family.omega0();
        let eq = self.element.equivalent(stroke, omega);
        Some(Eval {
            s: out.s,
            stroke,
            omega,
            residual: eq.coef_n_s_per_m.max(1e-300).ln() - ln_c,
            stiffness: eq.stiffness_n_per_m,
        })
    }
}

/// The element's first harmonic as the fixed points at `amplitudes` (m) on `curves`
/// evaluate it: for a Bouc–Wen element, whose every direct evaluation is a cycle
/// integration, a table over the strokes and frequencies the curves visit ([`Tabulated`];
/// the element itself outside it); the element itself for the closed forms.
pub fn harmonic_law(
    element: &MrElement,
    curves: &[(&dyn LinearFamily, &LinearCurve)],
    amplitudes: &[f64],
) -> Box<dyn FirstHarmonic> {
    if !matches!(element, MrElement::BoucWen { .. }) {
        return Box::new(*element);
    }
    let mut x = (f64::INFINITY, 0.0f64);
    let mut w = (f64::INFINITY, 0.0f64);
    for (family, curve) in curves {
        for p in &curve.points {
            let omega = p.s.im * family.omega0();
            if p.stroke_per_m > 0.0 && omega > 0.0 {
                x = (x.0.min(p.stroke_per_m), x.1.max(p.stroke_per_m));
                w = (w.0.min(omega), w.1.max(omega));
            }
        }
    }
    let a = amplitudes
        .iter()
        .filter(|a| **a > 0.0)
        .fold((f64::INFINITY, 0.0f64), |acc, &a| {
            (acc.0.min(a), acc.1.max(a))
        });
    if !(x.0 <= x.1 && w.0 <= w.1 && a.0 <= a.1) {
        return Box::new(*element);
    }
    Box::new(Tabulated::new(*element, (a.0 * x.0, a.1 * x.1), w))
}

/// Outer iterations on the element's stiffness.
const STIFFNESS_ITERATIONS: usize = 30;
/// Regula-falsi iterations per crossing.
const FALSI_ITERATIONS: usize = 60;

/// ln C_eq − ln C along the curve at antinode amplitude `amplitude_m`, and the indices i where
/// it falls through zero between points i and i + 1 (the element's coefficient drops below
/// the linear one: a fixed point the iteration C ← C_eq is attracted to).
fn residuals(
    family: &dyn LinearFamily,
    curve: &LinearCurve,
    element: &dyn FirstHarmonic,
    amplitude_m: f64,
) -> (Vec<f64>, Vec<usize>) {
    let omega0 = family.omega0();
    let g: Vec<f64> = curve
        .points
        .iter()
        .map(|p| {
            let eq = element.equivalent(amplitude_m * p.stroke_per_m, p.s.im * omega0);
            eq.coef_n_s_per_m.max(1e-300).ln() - p.coef.ln()
        })
        .collect();
    let crossings = (0..g.len().saturating_sub(1))
        .filter(|&i| g[i] > 0.0 && g[i + 1] <= 0.0)
        .collect();
    (g, crossings)
}

/// Whether a locked solution exists at antinode amplitude `amplitude_m`: at the top of the
/// curve, where the coefficient has saturated the mode, the element's coefficient still
/// exceeds it. (The mode may also have a sliding fixed point there: C·X need not rise
/// monotonically with C, as the mode's frequency and shape change.)
pub fn may_lock(
    family: &dyn LinearFamily,
    curve: &LinearCurve,
    element: &dyn FirstHarmonic,
    amplitude_m: f64,
) -> bool {
    let (g, _) = residuals(family, curve, element, amplitude_m);
    g.last().is_some_and(|&last| last > 0.0)
}

/// Whether the element locks at antinode amplitude `amplitude_m`: its coefficient exceeds
/// the linear one along the whole curve (no fixed point: it does not slide).
pub fn locks(
    family: &dyn LinearFamily,
    curve: &LinearCurve,
    element: &dyn FirstHarmonic,
    amplitude_m: f64,
) -> bool {
    let (g, crossings) = residuals(family, curve, element, amplitude_m);
    crossings.is_empty() && g.last().is_some_and(|&last| last > 0.0)
}

/// The fixed point of mode `curve.mode` at antinode amplitude `amplitude_m` with `element`.
pub fn fixed_point(
    family: &dyn LinearFamily,
    curve: &LinearCurve,
    element: &dyn FirstHarmonic,
    amplitude_m: f64,
) -> AmplitudePoint {
    let pts = &curve.points;
    let omega0 = family.omega0();
    let (g, crossings) = residuals(family, curve, element, amplitude_m);
    let at = |p: &CurvePoint, status| AmplitudePoint {
        amplitude_m,
        status,
        zeta: Some(-p.s.re / p.s.abs()),
        coef_n_s_per_m: p.coef,
        stiffness_n_per_m: 0.0,
        stroke_m: amplitude_m * p.stroke_per_m,
        omega_rad_s: p.s.im * omega0,
        crossings: 0,
    };
    let Some(&i) = crossings.first() else {
        // No crossing: above the curve everywhere (locked), or below it (the element gives
        // less than the smallest coefficient: the mode is as good as undamped by it).
        return match (g.first(), g.last()) {
            (Some(_), Some(&last)) if last > 0.0 => {
                at(&pts[pts.len() - 1], FixedPointStatus::Locked)
            }
            (Some(_), Some(_)) => below_curve(family, curve, element, amplitude_m)
                .unwrap_or_else(|| at(&pts[0], FixedPointStatus::Converged)),
            _ => AmplitudePoint {
                amplitude_m,
                status: FixedPointStatus::NotConverged,
                zeta: None,
                coef_n_s_per_m: f64::NAN,
                stiffness_n_per_m: 0.0,
                stroke_m: f64::NAN,
                omega_rad_s: f64::NAN,
                crossings: 0,
            },
        };
    };
    let probe = Probe {
        family,
        element,
        amplitude: amplitude_m,
        mode: curve.mode,
    };
    let mut point = polish(&probe, pts, i, g[i], g[i + 1]);
    point.crossings = crossings.len();
    point
}

/// The fixed point of an element that gives less than the curve's smallest coefficient at
/// every point: the mode with the element's own first harmonic at the stroke of the curve's
/// first point, solved directly (an element with C = 0 and no stiffness leaves the mode as
/// undamped as the family is without it, not at the curve's floor). None where that mode is
/// not found.
fn below_curve(
    family: &dyn LinearFamily,
    curve: &LinearCurve,
    element: &dyn FirstHarmonic,
    amplitude_m: f64,
) -> Option<AmplitudePoint> {
    let first = curve.points.first()?;
    let omega = first.s.im * family.omega0();
    let eq = element.equivalent(amplitude_m * first.stroke_per_m, omega);
    let sys = family.system(eq.coef_n_s_per_m, eq.stiffness_n_per_m);
    let s = solve_modes(&sys, curve.mode).cable(curve.mode)?.s?;
    Some(AmplitudePoint {
        amplitude_m,
        status: FixedPointStatus::Converged,
        zeta: Some((-s.re / s.abs()).max(0.0)),
        coef_n_s_per_m: eq.coef_n_s_per_m,
        stiffness_n_per_m: eq.stiffness_n_per_m,
        stroke_m: amplitude_m * stroke_per_m(family, &sys, s),
        omega_rad_s: s.im * family.omega0(),
        crossings: 0,
    })
}

/// Curve points each side of a crossing that [`polish`] re-examines when the element's
/// stiffness moves the crossing.
const WINDOW: usize = 3;
/// Halvings of a stiffness update whose crossing left the window.
const STIFFNESS_HALVINGS: usize = 4;

/// One end of a bracket: ln C, the root there, the residual.
#[derive(Clone, Copy)]
struct End {
    ln_c: f64,
    s: Complex<f64>,
    g: f64,
}

/// The crossing of segment (i, i + 1) polished by regula falsi (Illinois), the element's
/// stiffness K iterated outside it. A stiffness moves the crossing (it retunes a TMD): at
/// each new K the residual is evaluated again over the curve points within [`WINDOW`] of the
/// crossing and the nearest sign change taken; where there is none, the K step is halved.
fn polish(probe: &Probe, pts: &[CurvePoint], i: usize, ga: f64, gb: f64) -> AmplitudePoint {
    let (a, b) = (&pts[i], &pts[i + 1]);
    let failed = AmplitudePoint {
        amplitude_m: probe.amplitude,
        status: FixedPointStatus::NotConverged,
        zeta: None,
        coef_n_s_per_m: a.coef,
        stiffness_n_per_m: 0.0,
        stroke_m: probe.amplitude * a.stroke_per_m,
        omega_rad_s: a.s.im * probe.family.omega0(),
        crossings: 1,
    };
    let (lo, hi) = (
        i.saturating_sub(WINDOW),
        (i + 1 + WINDOW).min(pts.len() - 1),
    );
    let mut seeds: Vec<Complex<f64>> = pts[lo..=hi].iter().map(|p| p.s).collect();
    let end = |p: &CurvePoint, g: f64| End {
        ln_c: p.coef.ln(),
        s: p.s,
        g,
    };
    let mut bracket = (end(a, ga), end(b, gb));
    let mut k = 0.0;
    let mut last: Option<(f64, Eval)> = None;
    // The previous (k, K_eq(k) − k), for secant steps on the stiffness.
    let mut previous: Option<(f64, f64)> = None;
    for _ in 0..STIFFNESS_ITERATIONS {
        let Some((ln_c, e)) = falsi(probe, bracket.0, bracket.1, k) else {
            return failed;
        };
        let gap = e.stiffness - k;
        let settled = gap.abs() <= 1e-9 * (e.stiffness.abs() + ln_c.exp() * e.omega);
        let centre = ln_c;
        last = Some((ln_c, e));
        if settled {
            break;
        }
        // The fixed point K = K_eq(K): the plain update K ← K_eq, then secant steps on the
        // gap K_eq − K (it converges linearly where the secant converges superlinearly).
        let k_new = match previous {
            Some((kp, gp)) if gp != gap => k - gap * (k - kp) / (gap - gp),
            _ => k + gap,
        };
        previous = Some((k, gap));
        // At the new K the crossing usually stays in its segment: its two ends first, then
        // the window, then halved steps.
        let mut moved = still_brackets(probe, bracket, k_new).map(|br| (k_new, br));
        let mut step = 1.0;
        for _ in 0..=STIFFNESS_HALVINGS {
            if moved.is_some() {
                break;
            }
            let kt = k + step * (k_new - k);
            if let Some(br) = rebracket(probe, &pts[lo..=hi], &mut seeds, kt, centre) {
                moved = Some((kt, br));
            }
            step *= 0.5;
        }
        let Some((kt, br)) = moved else {
            return failed;
        };
        (k, bracket) = (kt, br);
    }
    let Some((ln_c, e)) = last else {
        return failed;
    };
    let verified = continues(a, b, e.s, k) || {
        let sys = probe.family.system(ln_c.exp(), k);
        solve_modes(&sys, probe.mode)
            .cable(probe.mode)
            .and_then(|m| m.s)
            .is_some_and(|s| (s - e.s).abs() <= 1e-7 * e.s.abs().max(1.0))
    };
    AmplitudePoint {
        amplitude_m: probe.amplitude,
        status: if verified {
            FixedPointStatus::Converged
        } else {
            FixedPointStatus::NotVerified
        },
        zeta: Some(-e.s.re / e.s.abs()),
        coef_n_s_per_m: ln_c.exp(),
        stiffness_n_per_m: k,
        stroke_m: e.stroke,
        omega_rad_s: e.omega,
        crossings: 1,
    }
}

/// The bracket's two ends evaluated again at stiffness `k`, if they still bracket a crossing.
fn still_brackets(probe: &Probe, (a, b): (End, End), k: f64) -> Option<(End, End)> {
    let end = |e: End| {
        let v = probe.eval(e.ln_c, k, e.s)?;
        Some(End {
            ln_c: e.ln_c,
            s: v.s,
            g: v.residual,
        })
    };
    let (a, b) = (end(a)?, end(b)?);
    (a.g > 0.0 && b.g <= 0.0).then_some((a, b))
}

/// The residuals at stiffness `k` over the window `pts` (its roots continued from `seeds`,
/// which are updated), and the sign change (+ to −) nearest ln C = `centre`.
fn rebracket(
    probe: &Probe,
    pts: &[CurvePoint],
    seeds: &mut [Complex<f64>],
    k: f64,
    centre: f64,
) -> Option<(End, End)> {
    let ends: Vec<Option<End>> = pts
        .iter()
        .zip(seeds.iter_mut())
        .map(|(p, seed)| {
            let ln_c = p.coef.ln();
            let e = probe.eval(ln_c, k, *seed)?;
            *seed = e.s;
            Some(End {
                ln_c,
                s: e.s,
                g: e.residual,
            })
        })
        .collect();
    ends.windows(2)
        .filter_map(|w| match (w[0], w[1]) {
            (Some(a), Some(b)) if a.g > 0.0 && b.g <= 0.0 => Some((a, b)),
            _ => None,
        })
        .min_by(|x, y| {
            let d = |b: &(End, End)| (0.5 * (b.0.ln_c + b.1.ln_c) - centre).abs();
            d(x).total_cmp(&d(y))
        })
}

/// Whether a root found between two verified curve points continues their branch without
/// a second look: no element stiffness (the curve's family itself), a calm segment (the
/// root moves by under [`CALM_SEGMENT`] of |S| from one point to the next, far from the
/// coalescence of a TMD's two modes), and the root within half the segment's length of it.
/// Elsewhere the verified root finder is asked again.
fn continues(a: &CurvePoint, b: &CurvePoint, s: Complex<f64>, k: f64) -> bool {
    let step = (b.s - a.s).abs();
    if k != 0.0 || step > CALM_SEGMENT * a.s.abs() {
        return false;
    }
    let d = b.s - a.s;
    let t = (((s - a.s) * d.conj()).re / d.norm_sqr().max(1e-300)).clamp(0.0, 1.0);
    (s - (a.s + d.scale(t))).abs() <= 0.5 * step + 1e-12 * s.abs()
}

/// See [`continues`].
const CALM_SEGMENT: f64 = 0.05;

fn falsi(probe: &Probe, a: End, b: End, k: f64) -> Option<(f64, Eval)> {
    let (mut xa, mut xb) = (a.ln_c, b.ln_c);
    let (mut sa, mut sb) = (a.s, b.s);
    let (mut ga, mut gb) = (a.g, b.g);
    if !(ga > 0.0 && gb <= 0.0) {
        return None;
    }
    let mut side = 0i8;
    for _ in 0..FALSI_ITERATIONS {
        let x = (xa * gb - xb * ga) / (gb - ga);
        let t = (x - xa) / (xb - xa);
        let seed = sa + (sb - sa).scale(t);
        let e = probe.eval(x, k, seed)?;
        let done = e.residual.abs() < 1e-11 || (xb - xa).abs() < 1e-12;
        if done {
            return Some((x, e));
        }
        if e.residual > 0.0 {
            (xa, ga, sa) = (x, e.residual, e.s);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        } else {
            (xb, gb, sb) = (x, e.residual, e.s);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{CableModel, Device};
    use std::f64::consts::PI;

    /// A dashpot (and spring) to ground on a taut string with T = L = m = 1 (ω0 = π):
    /// ξ_v = C/(2π), k̄ = K.
    struct Grounded {
        r: f64,
    }

    impl LinearFamily for Grounded {
        fn system(&self, c: f64, k: f64) -> FamilySystem {
            let coef = c / (2.0 * PI);
            let device = if k == 0.0 {
                Device::Viscous { coef }
            } else {
                Device::SpringDashpot { stiffness: k, coef }
            };
            Closed::new(CableModel::Taut, device, self.r).into()
        }
        fn relative(&self) -> bool {
            false
        }
        fn omega0(&self) -> f64 {
            PI
        }
        fn modes(&self) -> usize {
            2
        }
    }

    /// Friction alone near the end of a taut string (docs/model.md §11). With κ = πnrC/√(Tm),
    /// X = A·nπr/√(1 + κ²) and ω = nω0, C_eq = 4F/(πωX) gives κ = c·√(1 + κ²) with
    /// c = 4φ/(nπ²), φ = F·L/(T·A): κ = c/√(1 − c²), and Krenk's ζ/r = κ/(1 + κ²) becomes
    /// ζ/r = c·√(1 − c²) for c < 1, peaking at c = 1/√2 (φ = nπ²/(4√2), ζ = r/2) and
    /// locking at c = 1 (φ = nπ²/4).
    fn asymptote(phi: f64) -> f64 {
        let c = 4.0 * phi / (PI * PI);
        if c >= 1.0 {
            0.0
        } else {
            c * (1.0 - c * c).sqrt()
        }
    }

    #[test]
    fn friction_on_a_near_end_damper_follows_the_small_r_asymptote() {
        let r = 0.02;
        let family = Grounded { r };
        let curve = linear_curve(&family, 1, 1e-3, 1e6);
        assert!(
            curve.points.len() > 9 * CURVE_PER_DECADE,
            "the verified solver found mode 1 on the grid"
        );
        let zeta_at = |phi: f64| {
            let e = MrElement::Bingham {
                c0: 0.0,
                yield_force: phi,
            };
            fixed_point(&family, &curve, &e, 1.0)
        };
        let peak_phi = PI * PI / (4.0 * 2f64.sqrt());
        let mut best = (0.0, 0.0);
        for k in 1..=60 {
            let phi = 2.6 * k as f64 / 60.0;
            let p = zeta_at(phi);
            let zeta = p.zeta.unwrap();
            if phi <= 2.0 {
                // The finite-r correction is O(r) and grows towards the lock-up, where the
                // asymptote is steep: 0.1 % at φ = 0.5, 2 % at the peak, 4 % at φ = 2.
                assert_eq!(p.status, FixedPointStatus::Converged, "φ = {phi}");
                let want = asymptote(phi) * r;
                let tol = if phi <= 0.5 { 3e-3 } else { 0.05 };
                assert!(
                    (zeta / want - 1.0).abs() < tol,
                    "φ = {phi}: ζ = {zeta}, asymptote {want}"
                );
            }
            if zeta > best.1 {
                best = (phi, zeta);
            }
        }
        assert!((best.0 - peak_phi).abs() < 0.1, "peak at φ = {}", best.0);
        // The friction element's best equals the best viscous damper there: Krenk's exact
        // optimum ζ/r = 0.5106 at r = 0.02 (docs/model.md §8).
        assert!(
            (best.1 / r - 0.5106).abs() < 1e-3,
            "peak ζ/r = {}",
            best.1 / r
        );
        // Lock-up: find the smallest φ where the element no longer slides.
        assert_ne!(zeta_at(2.0).status, FixedPointStatus::Locked);
        assert_eq!(zeta_at(3.0).status, FixedPointStatus::Locked);
        let slides = |phi: f64| zeta_at(phi).status != FixedPointStatus::Locked;
        let (_, hi) = crate::numerics::edge(slides, 2.0, 3.0, 30, false);
        let lock = PI * PI / 4.0;
        eprintln!(
            "friction at r = {r}: peak ζ/r {:.4} at φ = {:.3}, locks at φ = {hi:.4}",
            best.1 / r,
            best.0
        );
        assert!(
            (hi / lock - 1.0).abs() < 0.03,
            "locks at φ = {hi}, not {lock}"
        );
    }

    #[test]
    fn a_tabulated_bouc_wen_element_gives_the_direct_fixed_points() {
        // Spencer's damper scaled to the unit string (yield-like force α·z_max ≈ 0.09 for
        // T = L = 1), near the end: the fixed points on its table against those on direct
        // cycle integrations, over amplitudes from pre-yield to sliding.
        let family = Grounded { r: 0.03 };
        let curve = linear_curve(&family, 1, 1e-3, 1e5);
        let e = crate::model::mr::MrModel::BoucWen {
            params: crate::model::mr::SPENCER_1997,
            force_scale: 1e-3,
            volts_per_a: 1.0,
        }
        .at(1.0);
        let amplitudes: Vec<f64> = (0..10).map(|i| 1e-3 * 10f64.powf(i as f64 / 3.0)).collect();
        let law = harmonic_law(&e, &[(&family, &curve)], &amplitudes);
        let mut zetas = Vec::new();
        for &a in &amplitudes {
            let (t, d) = (
                fixed_point(&family, &curve, law.as_ref(), a),
                fixed_point(&family, &curve, &e, a),
            );
            assert_eq!(t.status, d.status, "A = {a}");
            let (zt, zd) = (t.zeta.unwrap(), d.zeta.unwrap());
            assert!((zt / zd - 1.0).abs() < 1e-3, "A = {a}: {zt} vs {zd}");
            zetas.push(zd);
        }
        eprintln!(
            "Bouc–Wen on the unit string, ζ/r: {:?}",
            zetas.iter().map(|z| z / 0.03).collect::<Vec<_>>()
        );
        // The range spans the element's nonlinearity: ζ rises from its pre-yield
        // (viscoelastic) value to a peak where it slides, and falls as it slides freely.
        let peak = zetas.iter().cloned().fold(0.0f64, f64::max);
        assert!(peak > 1.2 * zetas[0] && peak > 1.2 * zetas[9], "{zetas:?}");
    }

    #[test]
    fn a_viscous_element_gives_the_linear_damping_at_every_amplitude() {
        let family = Grounded { r: 0.05 };
        let curve = linear_curve(&family, 1, 1e-2, 1e4);
        let c = 7.0;
        let linear = solve_modes(&family.system(c, 0.0), 2)
            .cable(1)
            .unwrap()
            .zeta()
            .unwrap();
        for a in [1e-3, 0.1, 10.0] {
            let p = fixed_point(&family, &curve, &MrElement::Viscous { coef: c }, a);
            assert_eq!(p.status, FixedPointStatus::Converged);
            assert!((p.zeta.unwrap() - linear).abs() < 1e-9, "{p:?} vs {linear}");
            assert!((p.coef_n_s_per_m - c).abs() < 1e-8 * c);
        }
    }

    #[test]
    fn a_list_s_family_has_the_one_device_family_s_curve() {
        // The 93 m cable (λ² from its sag) with a TMD at 0.3: the closed form against the
        // transfer-matrix function of the same one-device list, over the curve's whole span.
        let (l, m, t): (f64, f64, f64) = (93.0, 114.09, 5.017e6);
        let omega0 = PI / l * (t / m).sqrt();
        let lambda2 = 0.2743448002158297;
        let mass = 0.02 * m * l;
        let spring = mass * (0.97 * omega0).powi(2);
        let family = || PhysicalFamily {
            model: CableModel::from_lambda2(lambda2),
            position: 0.3,
            mass_per_m: m,
            length_m: l,
            tension_n: t,
            omega0,
            tmd: Some((mass, spring)),
            modes: 4,
        };
        let element = family();
        let design_c = 2.0 * mass * 0.97 * omega0 * 0.08;
        let network = element.device(design_c, 0.0).network().unwrap();
        let list = ListFamily {
            system: System::new(lambda2, 0.0, vec![(0.3, network)]).unwrap(),
            element: family(),
            index: 0,
        };
        for mode in [1, 2] {
            let (a, b) = (
                linear_curve(&element, mode, design_c * 1e-3, design_c * 1e4),
                linear_curve(&list, mode, design_c * 1e-3, design_c * 1e4),
            );
            let found = |c: &LinearCurve| c.points.iter().map(|p| p.coef).collect::<Vec<_>>();
            assert_eq!(found(&a), found(&b), "mode {mode}: the same points found");
            for (p, q) in a.points.iter().zip(&b.points) {
                assert!(
                    (p.s - q.s).abs() < 1e-7 * p.s.abs()
                        && (p.stroke_per_m / q.stroke_per_m - 1.0).abs() < 1e-6,
                    "mode {mode} at C = {}: {:?} {} against {:?} {}",
                    p.coef,
                    p.s,
                    p.stroke_per_m,
                    q.s,
                    q.stroke_per_m
                );
            }
        }
    }
}
