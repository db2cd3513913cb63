//! The verified modal solver: every root in the bands the first N cable modes occupy, the
//! damper root and any over-damped roots, labelled, with an argument-principle proof per band.
//!
//! Search region: Re S in [−X, +δ] (X from the device's far-field roots and every root found,
//! δ = [`RIGHT_EDGE`]), Im S from 0 up to an edge placed in the gap above the N-th cable mode
//! (and above the damper mode). The region is cut into bands between consecutive bare-cable
//! roots; in each band the number of roots found must equal the winding number of F.

use super::argument::{CountError, count_in_bands, count_in_circle};
use super::label::{Label, Labelled, damping_ratio, label_closed, label_system};
use super::newton::{Deflation, NewtonOptions, newton};
use crate::model::system::System;
use crate::model::{CableModel, Characteristic, Closed, Complex, Device, bare_modes};

/// Right edge of the search rectangle, Re S. Passive systems have no roots with Re S > 0;
/// the margin keeps undamped roots (Re S = 0) off the contour.
pub const RIGHT_EDGE: f64 = 0.05;
/// Two bare-cable roots closer than this share one band.
const MIN_BAND_GAP: f64 = 0.3;
/// The circle around S = 0 that counts the trivial root shrinks no further than this.
const MIN_ZERO_RADIUS: f64 = 1e-6;
/// The search region reaches no further left than this for a far-field root.
const MAX_FAR_FIELD: f64 = 1e3;
/// Extra bands the solver may add when the damper or a cable mode sits higher than expected.
const MAX_EXTRA_BANDS: usize = 12;

/// Verification status of one mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeStatus {
    /// Found, and its band's root count was proved by the argument principle.
    Ok,
    /// Found, but its band's count could not be made or did not match.
    Unverified,
    /// Not found: fewer roots were found than the mode numbering needs.
    Missing,
}

impl ModeStatus {
    /// The name reports use: "ok", "unverified" or "missing".
    pub fn name(self) -> &'static str {
        match self {
            ModeStatus::Ok => "ok",
            ModeStatus::Unverified => "unverified",
            ModeStatus::Missing => "missing",
        }
    }
}

/// One labelled mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// Damper or cable.
    pub label: Label,
    /// 0 for the damper mode, n for cable mode n.
    pub number: usize,
    /// The root, if found.
    pub s: Option<Complex<f64>>,
    /// |β(S)| for a TMD (with several devices: the damper mode's own device's, the largest
    /// of the mass-carrying devices' for a cable mode).
    pub amplitude_ratio: Option<f64>,
    /// Verification status.
    pub status: ModeStatus,
    /// The device a damper mode belongs to (its index as given; 0 for the one device).
    pub device: Option<usize>,
}

impl Mode {
    /// ζ = −Re S/|S| (1 for over-damped roots).
    pub fn zeta(&self) -> Option<f64> {
        self.s.map(damping_ratio)
    }
    /// |S| = ω/ω0.
    pub fn freq(&self) -> Option<f64> {
        self.s.map(|s| s.abs())
    }
}

/// The argument-principle check of one band.
#[derive(Clone, Debug, PartialEq)]
pub struct BandCheck {
    /// Lower edge, Im S (the lowest band is symmetric about the real axis).
    pub im_lo: f64,
    /// Upper edge, Im S.
    pub im_hi: f64,
    /// Zeros counted by the winding number, if the count succeeded.
    pub counted: Result<u32, CountError>,
    /// Zeros found (with S = 0's multiplicity, real roots, and both conjugates in the lowest
    /// band).
    pub found: u32,
}

impl BandCheck {
    /// Whether the count succeeded and matched.
    pub fn verified(&self) -> bool {
        self.counted == Ok(self.found)
    }
}

/// All modes of one system.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Damper modes first (the complex damper root, or the over-damped real roots), then
    /// cable modes 1..N.
    pub modes: Vec<Mode>,
    /// Whether every band was verified and no mode is missing.
    pub verified: bool,
    /// The band checks, bottom to top.
    pub bands: Vec<BandCheck>,
    /// Left edge of the search region, Re S.
    pub re_lo: f64,
    /// Multiplicity of the trivial root S = 0.
    pub zero_multiplicity: u32,
}

impl Spectrum {
    /// The damper mode (the complex one, or the least-damped over-damped root).
    pub fn damper(&self) -> Option<&Mode> {
        self.modes.iter().find(|m| m.label == Label::Damper)
    }
    /// Cable mode n (1-based).
    pub fn cable(&self, n: usize) -> Option<&Mode> {
        self.modes
            .iter()
            .find(|m| m.label == Label::Cable && m.number == n)
    }
}

/// What the verified solver needs of a cable with its devices: one device ([`Closed`]) or
/// several ([`System`]).
pub trait Modal: Characteristic<f64> {
    /// The order of the trivial root S = 0 of the characteristic function.
    fn zero_multiplicity(&self) -> u32;
    /// The devices' own roots (zeros of their D) with Im S ≥ 0, S ≠ 0.
    fn own_roots(&self) -> Vec<Complex<f64>>;
    /// The largest |S| of the own and far-field roots (how far left to search).
    fn far_field_radius(&self) -> f64;
    /// Frequencies of heavy mass devices on the cable's static stiffness (extra seeds).
    fn static_coupled_frequency(&self) -> Option<f64>;
    /// The bare cable (its modes seed the search and place the bands).
    fn cable_model(&self) -> CableModel<f64>;
    /// The labelling rule, over the complex roots (Im S > 0) and the real ones.
    fn label(&self, roots: &[Complex<f64>], real: &[f64]) -> Labelled;
    /// |β| reported for a root: of `device` for a damper mode, the largest for a cable mode.
    fn amplitude_ratio(&self, s: Complex<f64>, device: Option<usize>) -> Option<f64>;
}

impl Modal for Closed<f64> {
    fn zero_multiplicity(&self) -> u32 {
        Closed::zero_multiplicity(self)
    }
    fn own_roots(&self) -> Vec<Complex<f64>> {
        self.device.own_roots()
    }
    fn far_field_radius(&self) -> f64 {
        far_field_radius(&self.device)
    }
    fn static_coupled_frequency(&self) -> Option<f64> {
        static_coupled_frequency(self)
    }
    fn cable_model(&self) -> CableModel<f64> {
        self.model
    }
    fn label(&self, roots: &[Complex<f64>], real: &[f64]) -> Labelled {
        label_closed(self, roots, real)
    }
    fn amplitude_ratio(&self, s: Complex<f64>, _: Option<usize>) -> Option<f64> {
        // At an over-damped root next to the TMD's own real root β is 0/0: reported only
        // where finite.
        super::label::finite_beta(&self.device, s)
    }
}

impl Modal for System {
    fn zero_multiplicity(&self) -> u32 {
        System::zero_multiplicity(self)
    }
    fn own_roots(&self) -> Vec<Complex<f64>> {
        System::own_roots(self)
    }
    fn far_field_radius(&self) -> f64 {
        System::far_field_radius(self).min(MAX_FAR_FIELD)
    }
    fn static_coupled_frequency(&self) -> Option<f64> {
        None
    }
    fn cable_model(&self) -> CableModel<f64> {
        self.model()
    }
    fn label(&self, roots: &[Complex<f64>], real: &[f64]) -> Labelled {
        label_system(self, roots, real)
    }
    fn amplitude_ratio(&self, s: Complex<f64>, device: Option<usize>) -> Option<f64> {
        match device {
            Some(i) => System::amplitude_ratio(self, i, s),
            // Every device whose node moves (a TMD however damped: one past η ≈ 20–45
            // makes no mode of its own for the labels, yet its mass still swings).
            None => self
                .devices
                .iter()
                .filter_map(|d| System::amplitude_ratio(self, d.index, s))
                .reduce(f64::max),
        }
    }
}

/// Roots found so far: complex ones with Im S > 0 and negative real ones.
#[derive(Default)]
struct Found {
    complex: Vec<Complex<f64>>,
    real: Vec<f64>,
}

impl Found {
    fn is_known(&self, s: Complex<f64>) -> bool {
        let tol = 1e-8 * s.abs().max(1.0);
        if s.im == 0.0 {
            self.real.iter().any(|&r| (r - s.re).abs() <= tol)
        } else {
            self.complex.iter().any(|&z| (z - s).abs() <= tol)
        }
    }

    /// Deflation list: every found root and its conjugate.
    fn deflators(&self) -> Vec<Complex<f64>> {
        let mut out: Vec<Complex<f64>> = self.real.iter().map(|&r| Complex::real(r)).collect();
        for &z in &self.complex {
            out.push(z);
            out.push(z.conj());
        }
        out
    }

    /// Adds a converged Newton result, folded into the upper half plane. Returns whether it
    /// was new. A root equal to a known one is kept only when `multiple` says the deflated
    /// function vanished there, i.e. the root is multiple.
    fn add(&mut self, s: Complex<f64>, multiple: bool) -> bool {
        let mut s = if s.im < 0.0 { s.conj() } else { s };
        if s.im <= 1e-9 * s.abs().max(1.0) {
            s.im = 0.0;
        }
        if s.abs() < 1e-9 || (self.is_known(s) && !multiple) {
            return false;
        }
        if s.im == 0.0 {
            self.real.push(s.re);
        } else {
            self.complex.push(s);
        }
        true
    }
}

struct Solver<'a, M: Modal> {
    system: &'a M,
    found: Found,
    zero_multiplicity: u32,
    zero_radius: f64,
    re_lo: f64,
    options: NewtonOptions<f64>,
}

impl<'a, M: Modal> Solver<'a, M> {
    /// A search over `system` with the trivial root's (multiplicity, radius) `zero`: the
    /// negative real axis scanned in `samples` steps out to 100 times the far-field radius,
    /// then the devices' own roots seeded (and a heavy TMD's lowest root, far below its own
    /// root; a light TMD's is found from the own root and the bare-cable seeds).
    fn start(system: &'a M, (zero_multiplicity, zero_radius): (u32, f64), samples: usize) -> Self {
        let far = system.far_field_radius();
        let mut solver = Solver {
            system,
            found: Found::default(),
            zero_multiplicity,
            zero_radius,
            re_lo: -(4.0f64).max(1.25 * far + 1.0),
            options: NewtonOptions::reference(),
        };
        solver.scan_real_axis(100.0 * far.max(1.0), samples);
        solver.update_left_edge();
        let own_roots = system.own_roots();
        for &r in own_roots.iter().filter(|z| z.im > 0.0) {
            solver.seed(r);
        }
        if let Some(w) = system.static_coupled_frequency()
            && own_roots.iter().all(|z| w < 0.5 * z.abs())
        {
            solver.seed(Complex::new(-0.01 * w, w));
        }
        solver
    }

    fn seed(&mut self, seed: Complex<f64>) {
        // A seed on a known root would start on a pole of the deflated function.
        let seed = if self.found.is_known(seed) {
            seed + Complex::new(-1e-3, 1e-3)
        } else {
            seed
        };
        let deflators = self.found.deflators();
        let deflation = Deflation {
            roots: &deflators,
            zero_multiplicity: self.zero_multiplicity,
        };
        let out = newton(self.system, seed, &deflation, &self.options);
        if out.converged && out.s.re > self.re_lo && out.s.re < RIGHT_EDGE {
            let multiple = self.found.is_known(out.s) && self.is_multiple_root(out.s);
            self.found.add(out.s, multiple);
        }
    }

    /// Whether dF/dS vanishes at the root `s`: |F'(s)| is negligible against |F'| a short
    /// distance away (for a simple root the two are alike, for a multiple one F' ∝ distance).
    fn is_multiple_root(&self, s: Complex<f64>) -> bool {
        let delta = 1e-3 * s.abs().max(1.0);
        let here = self.system.characteristic(s).df.abs();
        let near = self
            .system
            .characteristic(s + Complex::new(-delta, delta))
            .df
            .abs();
        here < 1e-6 * near
    }

    /// Sign changes of F along the negative real axis, bisected to full precision.
    fn scan_real_axis(&mut self, extent: f64, samples: usize) {
        if samples == 0 {
            return;
        }
        let f = |x: f64| self.system.characteristic(Complex::real(-x)).f.re;
        let lo = self.zero_radius.ln();
        let hi = extent.ln();
        let mut prev_x = lo.exp();
        let mut prev_f = f(prev_x);
        for k in 1..=samples {
            let x = (lo + (hi - lo) * k as f64 / samples as f64).exp();
            let fx = f(x);
            if fx == 0.0 {
                self.found.add(Complex::real(-x), false);
            } else if (fx > 0.0) != (prev_f > 0.0) {
                let root = crate::model::bare::bisect(f, prev_x, x, prev_f);
                self.found.add(Complex::real(-root), false);
            }
            prev_x = x;
            prev_f = fx;
        }
    }

    /// The complex roots found below Im S = `top`, inside the search region.
    fn found_below(&self, top: f64) -> Vec<Complex<f64>> {
        self.found
            .complex
            .iter()
            .copied()
            .filter(|z| z.im < top && z.re > self.re_lo)
            .collect()
    }

    fn update_left_edge(&mut self) {
        let deepest = self
            .found
            .real
            .iter()
            .map(|r| r.abs())
            .chain(self.found.complex.iter().map(|z| z.re.abs()))
            .fold(0.0, f64::max);
        self.re_lo = self.re_lo.min(-(1.25 * deepest + 0.5));
    }

    /// Roots in a band, counted the way the winding number counts them.
    fn found_in_band(&self, im_lo: f64, im_hi: f64, lowest: bool) -> u32 {
        let upper = self
            .found
            .complex
            .iter()
            .filter(|z| z.im > im_lo.max(0.0) && z.im < im_hi && z.re > self.re_lo)
            .count() as u32;
        if lowest {
            let real = self.found.real.iter().filter(|&&r| r > self.re_lo).count() as u32;
            self.zero_multiplicity + real + 2 * upper
        } else {
            upper
        }
    }

    /// Extra seeds over a grid in one band, for when the count says a root is missing.
    fn search_band(&mut self, im_lo: f64, im_hi: f64, density: usize) {
        let lo = im_lo.max(0.02);
        for i in 0..density {
            let y = lo + (im_hi - lo) * (i as f64 + 0.5) / density as f64;
            for j in 0..density {
                let t = (j as f64 + 0.5) / density as f64;
                let x = self.re_lo * t * t; // denser near the imaginary axis
                self.seed(Complex::new(x - 0.01, y));
            }
        }
    }
}

/// The TMD's frequency on the cable's static stiffness at the device, T/(L·r1·r2) (a taut
/// cable): ν/√(1 + μπ²ν²·r1·r2). A heavy TMD's lowest root sits near it, far below its own
/// root and the first cable mode (μ = 10 at mid-span: 0.197 against the exact 0.1945).
fn static_coupled_frequency(system: &Closed<f64>) -> Option<f64> {
    let Device::Tmd {
        mass_ratio,
        freq_ratio,
        ..
    } = system.device
    else {
        return None;
    };
    let (r1, pi) = (system.position, std::f64::consts::PI);
    let stiffness_ratio = mass_ratio * pi * pi * freq_ratio * freq_ratio * r1 * (1.0 - r1);
    Some(freq_ratio / (1.0 + stiffness_ratio).sqrt())
}

/// The nearest of the device's own roots, its static coupled frequency and 1: the scale of
/// the neighbourhood of S = 0 that holds no other root.
fn nearest_own_scale(system: &impl Modal) -> f64 {
    system
        .own_roots()
        .iter()
        .map(|z| z.abs())
        .chain(system.static_coupled_frequency())
        .fold(1.0, f64::min)
}

/// Multiplicity of S = 0 ([`Closed::zero_multiplicity`]) and a radius around it with no other
/// root: the radius starts at a fifth of the nearest of the device's own roots, its static
/// coupled frequency and 1, and shrinks until the circle counts exactly the trivial root (a
/// root close to S = 0, the slow relaxation of a stiff dashpot or a heavy TMD's lowest mode,
/// is never taken for part of it).
fn trivial_root(system: &impl Modal) -> (u32, f64) {
    let order = system.zero_multiplicity();
    let mut radius = 0.2 * nearest_own_scale(system).max(1e-6);
    while radius > MIN_ZERO_RADIUS && count_in_circle(system, Complex::zero(), radius) != Ok(order)
    {
        radius /= 4.0;
    }
    (order, radius)
}

/// Largest |S| of the device's own roots and of its far-field roots
/// ([`Device::far_field_roots`]), at most [`MAX_FAR_FIELD`].
fn far_field_radius(device: &Device<f64>) -> f64 {
    let own = device
        .own_roots()
        .iter()
        .map(|z| z.abs())
        .fold(0.0, f64::max);
    let far = device.far_field_roots().map_or(0.0, |(upper, other)| {
        std::iter::once(upper)
            .chain(other)
            .map(|z| z.abs())
            .filter(|r| r.is_finite())
            .fold(0.0, f64::max)
            .min(MAX_FAR_FIELD)
    });
    own.max(far)
}

/// Band edges between bare frequencies `lo` and `hi`, kept away from the found roots.
fn choose_edge(lo: f64, hi: f64, found: &[Complex<f64>]) -> f64 {
    let gap = hi - lo;
    let clearance = |y: f64| {
        found
            .iter()
            .map(|z| (z.im - y).abs())
            .fold(f64::INFINITY, f64::min)
    };
    let mut best = (lo + 0.5 * gap, -1.0);
    for f in [0.5, 0.4, 0.6, 0.3, 0.7, 0.25, 0.75, 0.2, 0.8] {
        let y = lo + f * gap;
        let c = clearance(y);
        if c >= 0.05 * gap.min(1.0) {
            return y;
        }
        if c > best.1 {
            best = (y, c);
        }
    }
    best.0
}

/// Band edges for the bare frequencies `freqs` (increasing): the lowest band is symmetric
/// about the real axis, the top edge lies in the gap above the last frequency.
fn band_edges(freqs: &[f64], top: f64, found: &[Complex<f64>]) -> Vec<f64> {
    let mut edges = Vec::new();
    for w in freqs.windows(2) {
        if w[1] - w[0] >= MIN_BAND_GAP {
            edges.push(choose_edge(w[0], w[1], found));
        }
    }
    let last = *freqs.last().expect("at least one bare mode");
    if top - last >= MIN_BAND_GAP || edges.is_empty() {
        edges.push(choose_edge(last, top, found));
    }
    let first = edges[0];
    let mut out = vec![-first];
    out.extend(edges);
    out
}

/// All modes of `system` up to cable mode `modes`, labelled by the amplitude-ratio rule and
/// verified band by band.
pub fn solve_modes(system: &impl Modal, modes: usize) -> Spectrum {
    assert!(modes >= 1, "at least one cable mode");
    let mut solver = Solver::start(system, trivial_root(system), REAL_AXIS_SAMPLES);
    let mut seeded = 0;
    let mut bands_top = modes;
    loop {
        let bare = bare_modes(&system.cable_model(), bands_top + 1);
        let freqs: Vec<f64> = bare.iter().map(|m| m.freq).collect();
        for m in &bare[seeded.min(bare.len())..] {
            solver.seed(Complex::imag(m.freq));
        }
        seeded = bare.len();
        solver.update_left_edge();

        let edges = band_edges(&freqs[..bands_top], freqs[bands_top], &solver.found.complex);
        let bands = verify_bands(&mut solver, &edges);
        let top = *edges.last().unwrap();

        let inside = solver.found_below(top);
        let all_labels = system.label(&solver.found.complex, &solver.found.real);
        let damper_above = all_labels
            .dampers
            .iter()
            .any(|&(i, _)| solver.found.complex[i].im >= top);
        let dampers_inside = all_labels
            .dampers
            .iter()
            .filter(|&&(i, _)| solver.found.complex[i].im < top)
            .count();
        let cable_inside = inside.len().saturating_sub(dampers_inside);
        let enough = cable_inside >= modes && !damper_above;
        if enough || bands_top >= modes + MAX_EXTRA_BANDS {
            return assemble(system, &solver, &inside, bands, modes);
        }
        bands_top += 1;
    }
}

/// Real-axis samples of the verified solver.
const REAL_AXIS_SAMPLES: usize = 800;
/// Real-axis samples of the screen ([`screen_modes`]).
const SCREEN_REAL_SAMPLES: usize = 120;

/// An own root with ζ at least this (or a real one) makes the screen scan the real axis: a
/// heavily damped device may have over-damped roots that own its damper mode. Below it the
/// device's mode is complex, and the over-damped roots the scan would find (a stiff
/// dashpot's short-segment relaxation) label no device (docs/model.md §9).
pub const SCREEN_HEAVY_OWN_ZETA: f64 = 0.7;

/// A sweep's screen of the modes of `system` up to cable mode `modes`: the verified solver's
/// seeds, deflated Newton and labels, without the argument-principle counts, and with a
/// coarser scan of the real axis only where a device is heavily damped
/// ([`SCREEN_HEAVY_OWN_ZETA`]). Every mode is [`ModeStatus::Unverified`]; a design chosen
/// on it is re-solved with [`solve_modes`].
pub fn screen_modes(system: &impl Modal, modes: usize) -> Spectrum {
    assert!(modes >= 1, "at least one cable mode");
    let own = system.own_roots();
    let zero = (
        system.zero_multiplicity(),
        0.05 * nearest_own_scale(system).max(1e-6),
    );
    let heavy = own
        .iter()
        .any(|z| z.im == 0.0 || -z.re >= SCREEN_HEAVY_OWN_ZETA * z.abs());
    let samples = if heavy { SCREEN_REAL_SAMPLES } else { 0 };
    let mut solver = Solver::start(system, zero, samples);
    let bare = bare_modes(&system.cable_model(), modes + 2);
    for m in &bare {
        solver.seed(Complex::imag(m.freq));
    }
    solver.update_left_edge();
    let top = 0.5 * (bare[modes].freq + bare[modes + 1].freq);
    let inside = solver.found_below(top);
    assemble(system, &solver, &inside, Vec::new(), modes)
}

/// Counts every band and, where a band holds more roots than were found, searches it.
fn verify_bands(solver: &mut Solver<'_, impl Modal>, edges: &[f64]) -> Vec<BandCheck> {
    let mut counts = count_in_bands(solver.system, solver.re_lo, RIGHT_EDGE, edges);
    let mut bands = Vec::with_capacity(counts.len());
    for (k, w) in edges.windows(2).enumerate() {
        let lowest = k == 0;
        let counted = std::mem::replace(&mut counts[k], Ok(0));
        let mut found = solver.found_in_band(w[0], w[1], lowest);
        if let Ok(c) = counted {
            for density in [4, 8, 14] {
                if found >= c {
                    break;
                }
                solver.search_band(w[0].max(0.0), w[1], density);
                found = solver.found_in_band(w[0], w[1], lowest);
            }
        }
        bands.push(BandCheck {
            im_lo: w[0],
            im_hi: w[1],
            counted,
            found,
        });
    }
    bands
}

fn band_of(bands: &[BandCheck], s: Complex<f64>) -> Option<&BandCheck> {
    bands.iter().find(|b| s.im >= b.im_lo && s.im < b.im_hi)
}

fn assemble<M: Modal>(
    system: &M,
    solver: &Solver<'_, M>,
    inside: &[Complex<f64>],
    bands: Vec<BandCheck>,
    modes: usize,
) -> Spectrum {
    let mut real: Vec<f64> = solver
        .found
        .real
        .iter()
        .copied()
        .filter(|&r| r > solver.re_lo)
        .collect();
    real.sort_by(|a, b| b.total_cmp(a)); // least damped (closest to 0) first
    let labels = system.label(inside, &real);
    let status_of = |s: Complex<f64>| match band_of(&bands, s) {
        Some(b) if b.verified() => ModeStatus::Ok,
        _ => ModeStatus::Unverified,
    };
    let beta = |s: Complex<f64>, device: Option<usize>| system.amplitude_ratio(s, device);
    let mut out = Vec::new();
    for &(i, device) in &labels.dampers {
        let s = inside[i];
        out.push(Mode {
            label: Label::Damper,
            number: 0,
            s: Some(s),
            amplitude_ratio: beta(s, Some(device)),
            status: status_of(s),
            device: Some(device),
        });
    }
    for (k, &r) in real.iter().enumerate() {
        let s = Complex::real(r);
        let device = labels.real_owners.get(k).copied().flatten();
        out.push(Mode {
            label: Label::Damper,
            number: 0,
            s: Some(s),
            amplitude_ratio: beta(s, device),
            status: status_of(s),
            device,
        });
    }
    for n in 1..=modes {
        let mode = match labels.cable.get(n - 1) {
            Some(&i) => {
                let s = inside[i];
                Mode {
                    label: Label::Cable,
                    number: n,
                    s: Some(s),
                    amplitude_ratio: beta(s, None),
                    status: status_of(s),
                    device: None,
                }
            }
            None => Mode {
                label: Label::Cable,
                number: n,
                s: None,
                amplitude_ratio: None,
                status: ModeStatus::Missing,
                device: None,
            },
        };
        out.push(mode);
    }
    let verified =
        bands.iter().all(BandCheck::verified) && out.iter().all(|m| m.status == ModeStatus::Ok);
    Spectrum {
        modes: out,
        verified,
        bands,
        re_lo: solver.re_lo,
        zero_multiplicity: solver.zero_multiplicity,
    }
}
