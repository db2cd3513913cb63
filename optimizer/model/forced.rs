//! Forced response to a uniform harmonic load f·e^{jωt} (docs/model.md §6), and the mode shapes
//! of free vibration, from the same Green's-function formulation.
//!
//! In units of fL²/T, with κ = βL, κ² = π²(S² + c̄S), S = jω/ω0, the cable displacement obeys
//! −v'' + κ²v = q − Z·v_c·δ(ξ − r1), q = 1 − λ²∫v (the sag term acts as a uniform load),
//! Z = ZL/T the device (μπ²S²β(S) for a TMD, 2π²ξ_v·S for a dashpot). So
//! v = (q/κ²)·U(ξ) − Z·v_c·G(ξ, r1), with U = 1 − cosh(κ(ξ − ½))/cosh(κ/2) and G the Green's
//! function sinh(κξ<)·sinh(κ(1 − ξ>))/(κ sinh κ); v_c and q solve two linear equations.
//! Dividing the first by G(r1, r1) gives the first equation of docs/model.md §6. The tensioned beam's
//! fields come from its boundary-value problem ([`super::beam_field`]).

use super::beam_field::BeamField;
use super::characteristic::{CableModel, Closed};
use super::complex::Complex;
use super::device::Device;
use super::system::System;

type C = Complex<f64>;

fn sinh(z: C) -> C {
    (z.exp() - (-z).exp()).scale(0.5)
}
fn cosh(z: C) -> C {
    (z.exp() + (-z).exp()).scale(0.5)
}

/// The device term Z = Z·L/T at S (0 without a device).
pub fn device_term(device: &Device<f64>, s: C) -> C {
    let pi2 = std::f64::consts::PI.powi(2);
    match *device {
        Device::None => C::zero(),
        Device::Tmd { mass_ratio, .. } => {
            s * s * device.amplitude_ratio(s).unwrap() * (mass_ratio * pi2)
        }
        Device::Viscous { coef } => s * (2.0 * pi2 * coef),
        Device::SpringDashpot { stiffness, coef } => s * (2.0 * pi2 * coef) + stiffness,
        // πS·N/D with N = 2πξk̄_s, D = k̄_s + 2π²ξS.
        Device::SupportedViscous { coef, support } => {
            let c = s * (2.0 * pi2 * coef);
            c * support / (c + support)
        }
    }
}

/// The uniform-load shape U(ξ) = 1 − cosh(κ(ξ − ½))/cosh(κ/2) (κ²v = U solves −v'' + κ²v = 1).
fn shape_u(kappa: C, xi: f64) -> C {
    C::one() - cosh(kappa * (xi - 0.5)) / cosh(kappa * 0.5)
}

/// G(ξ, r): −G'' + κ²G = δ(ξ − r), G(0) = G(1) = 0.
fn green(kappa: C, xi: f64, r: f64) -> C {
    let (lo, hi) = if xi < r { (xi, r) } else { (r, xi) };
    sinh(kappa * lo) * sinh(kappa * (1.0 - hi)) / (kappa * sinh(kappa))
}

/// κ² = π²(S² + c̄S), with the square root of positive real part.
fn kappa(s: C, cable_damping: f64) -> C {
    let pi2 = std::f64::consts::PI.powi(2);
    (s * s + s * cable_damping).scale(pi2).sqrt()
}

/// The 2×2 system in (v_c, q) at S: rows [[1 + Z G11, −U(r1)/κ²], [−λ² Z U(r1)/κ², 1 + λ² I_U/κ²]],
/// right-hand side (0, `load`).
fn system_matrix(system: &Closed<f64>, s: C, cable_damping: f64) -> ([[C; 2]; 2], C, C) {
    let k = kappa(s, cable_damping);
    let k2 = k * k;
    let r1 = system.position;
    let lambda2 = system.model.lambda2();
    let z = device_term(&system.device, s);
    let u1 = shape_u(k, r1);
    let g11 = green(k, r1, r1);
    let int_u = C::one() - (sinh(k * 0.5) / cosh(k * 0.5)).scale(2.0) / k;
    let m = [
        [C::one() + z * g11, -(u1 / k2)],
        [
            -(z * u1 / k2).scale(lambda2),
            C::one() + (int_u / k2).scale(lambda2),
        ],
    ];
    (m, k, z)
}

/// The displacement field at S for a unit uniform load: (v_c, q, κ, Z).
fn solve(system: &Closed<f64>, s: C, cable_damping: f64) -> (C, C, C, C) {
    let (m, k, z) = system_matrix(system, s, cable_damping);
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    // Right-hand side (0, 1).
    let vc = -(m[0][1]) / det;
    let q = m[0][0] / det;
    (vc, q, k, z)
}

fn field(system: &Closed<f64>, vc: C, q: C, k: C, z: C, xi: f64) -> C {
    q * shape_u(k, xi) / (k * k) - z * vc * green(k, xi, system.position)
}

/// Mid-span displacement per unit uniform load, in units of fL²/T, at ω/ω0 = `freq`
/// (cable damping c̄ = c/(mω0)).
pub fn midspan_response(system: &Closed<f64>, freq: f64, cable_damping: f64) -> C {
    // Avoid the removable singularity at S = 0 (the static limit is approached, not hit).
    let s = C::new(0.0, freq.max(1e-9));
    if let CableModel::Beam { xi, ends } = system.model {
        let kappa2 = (s * s + s * cable_damping).scale(std::f64::consts::PI.powi(2));
        let z = device_term(&system.device, s);
        // Singular only at an undamped resonance, where the response is unbounded.
        return BeamField::forced(kappa2, z, system.position, xi, ends)
            .map_or(C::new(f64::INFINITY, 0.0), |f| f.at(0.5));
    }
    let (vc, q, k, z) = solve(system, s, cable_damping);
    field(system, vc, q, k, z, 0.5)
}

/// The displacement field of free vibration at a root S, unnormalised.
///
/// Piecewise v = A·sinh(κξ) + P(ξ) on [0, r1], v = B·sinh(κ(1 − ξ)) + P(ξ) on [r1, 1], with
/// the sag's uniform-load part P = p·(cosh(κ/2) − cosh(κ(ξ − ½))) (entire in κ). Continuity
/// at r1, the slope jump Z·v_c there, and p's own equation q = −λ²∫v make a singular 3×3
/// system at a root; (A, B, p) is its null vector.
fn free_field(system: &Closed<f64>, s: C) -> FreeField {
    match system.model {
        CableModel::Beam { xi, ends } => FreeField::Beam(BeamField::free_with(
            s,
            system.intrinsic,
            &[(system.position, device_term(&system.device, s))],
            xi,
            ends,
        )),
        _ => FreeField::String(string_field(system, s), system.position),
    }
}

/// A free-vibration field: a string's closed form, a tensioned beam's, or a cable's with
/// several devices.
enum FreeField {
    String(StringField, f64),
    Beam(BeamField),
    System(SystemField),
}

/// The free field of a cable with p devices at a root S, shot from the end ξ = 0:
/// v(ξ) = a·sinh(κξ)/κ + (q/κ²)·W(ξ) + Σ_{r_j < ξ} Z_j·v_j·sinh(κ(ξ − r_j))/κ, with
/// W = 1 − cosh(κξ) the uniform load's part that leaves the end at rest, and
/// (a, v_1 … v_p, q) the null vector of [`shooting_matrix`] (no load).
///
/// Every entry is entire in κ. The Green's-function form of the forced response divides by
/// sinh κ, which vanishes at the bare cable's roots κ = inπ: a mode with a device at its node
/// (a TMD at mid-span in mode 2) is such a root, and that form read phantom device motion
/// there. Shot from the end, the node mode is a ≠ 0 with v_j = 0.
struct SystemField {
    k: C,
    /// v′(0).
    a: C,
    q: C,
    /// Z_j·v_j, by device in device order.
    zv: Vec<C>,
    /// v_j.
    v: Vec<C>,
    r: Vec<f64>,
}

impl SystemField {
    fn at(&self, xi: f64) -> C {
        let k = self.k;
        let mut out = self.a * sinh(k * xi) / k + self.q * (C::one() - cosh(k * xi)) / (k * k);
        for (zv, &r) in self.zv.iter().zip(&self.r) {
            if r < xi {
                out += *zv * sinh(k * (xi - r)) / k;
            }
        }
        out
    }
}

/// The (p + 2)-square matrix of the shooting form of [`SystemField`] at S, over the
/// unknowns (a, v_1 … v_p, q): row j defines v_j = v(r_j); row p + 1 is v(1) = 0 and row
/// p + 2 the sag's q + λ²∫v = 0 (∫W = 1 − sinh κ/κ, ∫ of a device's term
/// (cosh(κ(1 − r)) − 1)/κ²). Singular at a root. Also κ and the device terms Z_j.
fn shooting_matrix(
    system: &System,
    s: C,
) -> (nalgebra::DMatrix<nalgebra::Complex<f64>>, C, Vec<C>) {
    type Z = nalgebra::Complex<f64>;
    let z_of = |c: C| Z::new(c.re, c.im);
    let k = kappa(s, system.intrinsic);
    let k2 = k * k;
    let lambda2 = system.lambda2;
    let p = system.devices.len();
    let (r, z): (Vec<f64>, Vec<C>) = device_terms(system, s).into_iter().unzip();
    let n = p + 2;
    let mut m = nalgebra::DMatrix::<Z>::zeros(n, n);
    // Rows 0..p: v_j − v(r_j) = 0; columns: 0 = a, 1 + i = v_i, p + 1 = q.
    for j in 0..p {
        m[(j, 0)] = z_of(-(sinh(k * r[j]) / k));
        m[(j, 1 + j)] += Z::new(1.0, 0.0);
        m[(j, p + 1)] = z_of(-((C::one() - cosh(k * r[j])) / k2));
        for i in 0..p {
            if r[i] < r[j] {
                m[(j, 1 + i)] -= z_of(z[i] * sinh(k * (r[j] - r[i])) / k);
            }
        }
    }
    let (r_end, r_sag) = (p, p + 1);
    m[(r_end, 0)] = z_of(sinh(k) / k);
    m[(r_end, p + 1)] = z_of((C::one() - cosh(k)) / k2);
    m[(r_sag, 0)] = z_of(((cosh(k) - C::one()) / k2).scale(lambda2));
    m[(r_sag, p + 1)] = z_of(C::one() + ((C::one() - sinh(k) / k) / k2).scale(lambda2));
    for i in 0..p {
        m[(r_end, 1 + i)] = z_of(z[i] * sinh(k * (1.0 - r[i])) / k);
        m[(r_sag, 1 + i)] = z_of((z[i] * (cosh(k * (1.0 - r[i])) - C::one()) / k2).scale(lambda2));
    }
    (m, k, z)
}

/// The (p + 1)×(p + 1) matrix of the system's Green's-function system at S with cable
/// damping c̄ = `cable_damping`, with κ and the device terms Z_j.
fn system_field_matrix(
    system: &System,
    s: C,
    cable_damping: f64,
) -> (nalgebra::DMatrix<nalgebra::Complex<f64>>, C, Vec<C>) {
    let k = kappa(s, cable_damping);
    let k2 = k * k;
    let lambda2 = system.lambda2;
    let p = system.devices.len();
    let (r, z): (Vec<f64>, Vec<C>) = device_terms(system, s).into_iter().unzip();
    let int_u = C::one() - (sinh(k * 0.5) / cosh(k * 0.5)).scale(2.0) / k;
    type Z = nalgebra::Complex<f64>;
    let z_of = |c: C| Z::new(c.re, c.im);
    let n = p + 1;
    let mut a = nalgebra::DMatrix::<Z>::zeros(n, n);
    for i in 0..p {
        for j in 0..p {
            a[(i, j)] = z_of(z[j] * green(k, r[i], r[j]));
        }
        a[(i, i)] += Z::new(1.0, 0.0);
        a[(i, p)] = z_of(-(shape_u(k, r[i]) / k2));
        a[(p, i)] = z_of(-(z[i] * shape_u(k, r[i]) / k2).scale(lambda2));
    }
    a[(p, p)] = z_of(C::one() + (int_u / k2).scale(lambda2));
    (a, k, z)
}

fn system_field(system: &System, s: C) -> SystemField {
    let (m, k, z) = shooting_matrix(system, s);
    let p = system.devices.len();
    // The right singular vector of the smallest singular value (the matrix is singular at a
    // root).
    let svd = m.svd(false, true);
    let v_t = svd.v_t.expect("asked for V^H");
    let i = (0..p + 2)
        .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
        .expect("at least a and q");
    let null: Vec<C> = (0..p + 2)
        .map(|j| {
            let x = v_t[(i, j)].conj();
            C::new(x.re, x.im)
        })
        .collect();
    let v = null[1..=p].to_vec();
    SystemField {
        k,
        a: null[0],
        q: null[p + 1],
        zv: (0..p).map(|j| z[j] * v[j]).collect(),
        v,
        r: system.devices.iter().map(|d| d.position).collect(),
    }
}

/// One device's motion in a mode of a cable with several devices, per unit antinode
/// amplitude of the cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeviceMotion {
    /// The device's index as given.
    pub index: usize,
    /// |v(r_j)| over the antinode amplitude.
    pub participation: f64,
    /// The stroke: |1 − β|·|v(r_j)| for a device with a mass (its mass against the cable),
    /// |v(r_j)| for one to ground.
    pub stroke: f64,
    /// |Z_j·v(r_j)|: the force on the cable, in units of T/L times the antinode amplitude.
    pub force: f64,
    /// Where the antinode is, ξ.
    pub antinode: f64,
}

/// Each device's motion in the mode at root S of `system`, by index as given.
pub fn device_motions(system: &System, s: C) -> Vec<DeviceMotion> {
    // The field, and (v_j, Z_j·v_j) at each device in device order.
    let (free, at_devices): (FreeField, Vec<(C, C)>) = match system.bending {
        Some((xi, ends)) => {
            let terms = device_terms(system, s);
            let field = BeamField::free_with(s, system.intrinsic, &terms, xi, ends);
            let at = terms
                .iter()
                .map(|&(r, z)| {
                    let v = field.at(r);
                    (v, z * v)
                })
                .collect();
            (FreeField::Beam(field), at)
        }
        None => {
            let field = system_field(system, s);
            let at = field
                .v
                .iter()
                .copied()
                .zip(field.zv.iter().copied())
                .collect();
            (FreeField::System(field), at)
        }
    };
    let (antinode, anchor) = antinode(&free, s, Antinode::Exact);
    // The antinode is the largest |v| over the cable, the devices' points included (a
    // search between stations could stop just below a device at the peak).
    let amp = at_devices
        .iter()
        .map(|(v, _)| v.abs())
        .fold(anchor.abs(), f64::max)
        .max(1e-300);
    let mut out: Vec<DeviceMotion> = system
        .devices
        .iter()
        .zip(&at_devices)
        .map(|(d, &(v, zv))| {
            let at = v.abs() / amp;
            let stroke = d
                .network
                .amplitude_ratio(s)
                .map_or(at, |b| (C::one() - b).abs() * at);
            DeviceMotion {
                index: d.index,
                participation: at,
                stroke,
                force: zv.abs() / amp,
                antinode,
            }
        })
        .collect();
    out.sort_by_key(|m| m.index);
    out
}

/// The devices' terms (position, Z·L/T = πS·N/D) at S, in device order.
fn device_terms(system: &System, s: C) -> Vec<(f64, C)> {
    system
        .devices
        .iter()
        .map(|d| (d.position, s.scale(std::f64::consts::PI) * d.ratio.x(s)))
        .collect()
}

impl FreeField {
    /// v(ξ).
    fn at(&self, xi: f64) -> C {
        match self {
            FreeField::Beam(field) => field.at(xi),
            FreeField::System(field) => field.at(xi),
            FreeField::String(StringField { k, a, b, p }, r1) => {
                let part = *p * (cosh(*k * 0.5) - cosh(*k * (xi - 0.5)));
                if xi <= *r1 {
                    *a * sinh(*k * xi) + part
                } else {
                    *b * sinh(*k * (1.0 - xi)) + part
                }
            }
        }
    }

    /// v at the stations ξ = i/n, i = 0..=n. A string's exponentials e^{±κξ} follow by one
    /// complex multiplication per station (rounding grows like n·ε, far below any use
    /// here); a beam's by its own recurrences ([`BeamField::stations`]).
    fn stations(&self, n: usize) -> Vec<C> {
        let (k, a, b, p, r1) = match self {
            FreeField::Beam(field) => return field.stations(n),
            FreeField::System(field) => {
                return (0..=n).map(|i| field.at(i as f64 / n as f64)).collect();
            }
            FreeField::String(StringField { k, a, b, p }, r1) => (k, a, b, p, r1),
        };
        let (k, a, b, p, r1) = (*k, *a, *b, *p, *r1);
        let h = 1.0 / n as f64;
        let (up, down) = ((k * h).exp(), (-(k * h)).exp());
        let (e1, e_1) = (k.exp(), (-k).exp());
        let (half, half_inv) = ((k * 0.5).exp(), (-(k * 0.5)).exp());
        let ch = (half + half_inv).scale(0.5);
        let (mut e, mut f) = (C::one(), C::one());
        let mut out = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let xi = i as f64 * h;
            let part = p * (ch - (e * half_inv + f * half).scale(0.5));
            let v = if xi <= r1 {
                a * (e - f).scale(0.5)
            } else {
                b * (e1 * f - e_1 * e).scale(0.5)
            };
            out.push(v + part);
            e *= up;
            f *= down;
        }
        out
    }
}

/// The free field of a taut or sagging string: κ and the null vector (A, B, p).
struct StringField {
    k: C,
    a: C,
    b: C,
    p: C,
}

fn string_field(system: &Closed<f64>, s: C) -> StringField {
    let k = kappa(s, system.intrinsic);
    let r1 = system.position;
    let r2 = 1.0 - r1;
    let lambda2 = system.model.lambda2();
    let z = device_term(&system.device, s);
    let (sa, ca, sb, cb) = (sinh(k * r1), cosh(k * r1), sinh(k * r2), cosh(k * r2));
    let ch = cosh(k * 0.5);
    let p1 = ch - cosh(k * (r1 - 0.5));
    let int_p = ch - (sinh(k * 0.5) / k).scale(2.0);
    // Rows: continuity; slope jump v'(r1+) − v'(r1−) = Z·v_c (P is smooth, its slope cancels);
    // q + λ²∫v = 0 with q = κ² cosh(κ/2)·p.
    let rows = [
        [sa, -sb, C::zero()],
        [-(k * ca) - z * sa, -(k * cb), -(z * p1)],
        [
            (ca - C::one()) / k * lambda2,
            (cb - C::one()) / k * lambda2,
            k * k * ch + int_p * lambda2,
        ],
    ];
    let cross = |a: &[C; 3], b: &[C; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let norm = |v: &[C; 3]| v.iter().map(|x| x.norm_sqr()).sum::<f64>();
    let candidates = [
        cross(&rows[0], &rows[1]),
        cross(&rows[0], &rows[2]),
        cross(&rows[1], &rows[2]),
    ];
    let [a, b, p] = candidates
        .into_iter()
        .max_by(|x, y| norm(x).total_cmp(&norm(y)))
        .unwrap();
    StringField { k, a, b, p }
}

/// How finely the antinode (the largest |v| over the cable) is searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Antinode {
    /// The mode shapes' search: about 16 stations per half-wave, the three largest maxima
    /// refined by golden sections to 10⁻⁹ of the length.
    Exact,
    /// A sweep's screen: about 6 stations per half-wave and the four largest maxima
    /// refined to 10⁻⁵ of the length. A sine sampled that coarsely has its peak bracketed by
    /// the neighbouring stations, so the refined maximum is the exact one unless a fifth
    /// antinode is within the sampling error (~3 %) of the four, when it is that close to
    /// the maximum (within 3·10⁻⁴ of [`Antinode::Exact`]; a test checks).
    Screen,
    /// The screen's stations alone: never above the true antinode, and for a field that
    /// varies like a sine of the mode's wavelength within 1 − cos(π/12) ≈ 3.5 % of it. The
    /// stroke it gives is an upper bound.
    Scan,
}

impl Antinode {
    /// (stations per unit of |S|, least stations, maxima refined, golden-section steps).
    fn search(self) -> (f64, usize, usize, usize) {
        match self {
            Antinode::Exact => (32.0, 64, 3, 45),
            Antinode::Screen => (12.0, 16, 4, 20),
            Antinode::Scan => (12.0, 16, 0, 0),
        }
    }
}

/// The largest |v(ξ)| over the cable, and where it is: a scan at a density that follows the
/// mode's wavelength, the largest local maxima refined by golden sections.
fn antinode(v: &FreeField, s: C, search: Antinode) -> (f64, C) {
    let (per_freq, least, refined, steps) = search.search();
    let n = ((per_freq * (s.abs() + 2.0)).ceil() as usize).clamp(least, 4000);
    let h = 1.0 / n as f64;
    let field = v.stations(n);
    let scan: Vec<f64> = field.iter().map(|x| x.abs()).collect();
    let mut maxima: Vec<usize> = (0..=n)
        .filter(|&i| (i == 0 || scan[i] >= scan[i - 1]) && (i == n || scan[i] >= scan[i + 1]))
        .collect();
    maxima.sort_by(|&a, &b| scan[b].total_cmp(&scan[a]));
    let top = maxima.first().copied().unwrap_or(0);
    let best_station = (top as f64 * h, field[top]);
    maxima.truncate(refined);
    maxima
        .into_iter()
        .map(|i| {
            let (a, b) = ((i as f64 - 1.0) * h, (i as f64 + 1.0) * h);
            let x = golden_section_max(
                |x| v.at(x.clamp(0.0, 1.0)).abs(),
                a.max(0.0),
                b.min(1.0),
                steps,
            );
            let at = v.at(x);
            if at.abs() >= scan[i] {
                (x, at)
            } else {
                (i as f64 * h, field[i])
            }
        })
        .chain(std::iter::once(best_station))
        .max_by(|p, q| p.1.abs().total_cmp(&q.1.abs()))
        .expect("at least the best station")
}

/// The mode shape at a root S sampled at `points` + 1 stations ξ = i/points, rotated and
/// scaled so that the antinode (the largest |v| over the cable) is 1.
pub fn mode_shape(system: &Closed<f64>, s: C, points: usize) -> Vec<C> {
    let v = free_field(system, s);
    let (_, anchor) = antinode(&v, s, Antinode::Exact);
    let raw: Vec<C> = (0..=points)
        .map(|i| v.at(i as f64 / points as f64))
        .collect();
    let peak = anchor.abs().max(1e-300);
    let phase = anchor.conj().scale(1.0 / peak);
    raw.iter().map(|x| (*x * phase).scale(1.0 / peak)).collect()
}

/// |v(r1)| over the antinode amplitude of the mode at root S: how much of the cable's motion
/// the device sees.
pub fn device_participation(system: &Closed<f64>, s: C) -> f64 {
    participation(system, s, Antinode::Exact)
}

fn participation(system: &Closed<f64>, s: C, search: Antinode) -> f64 {
    let v = free_field(system, s);
    let (_, anchor) = antinode(&v, s, search);
    let at = v.at(system.position).abs();
    at / anchor.abs().max(at).max(1e-300)
}

/// The device's stroke per unit antinode amplitude in the mode at root S: the relative
/// motion |1 − β|·|v(r1)| of a TMD's mass and the cable (docs/model.md §1), or |v(r1)| for a
/// device to ground, over the largest |v|.
pub fn device_stroke(system: &Closed<f64>, s: C) -> f64 {
    device_stroke_by(system, s, Antinode::Exact)
}

/// [`device_stroke`] with the antinode searched as `search` says.
pub fn device_stroke_by(system: &Closed<f64>, s: C, search: Antinode) -> f64 {
    relative_motion(&system.device, s, participation(system, s, search))
}

/// The stroke of `device` in the mode at root S when the cable moves `at_device` where it
/// hangs: |1 − β|·at_device for a TMD, at_device for a device to ground.
pub fn relative_motion(device: &Device<f64>, s: C, at_device: f64) -> f64 {
    device
        .amplitude_ratio(s)
        .map_or(at_device, |b| (C::one() - b).abs() * at_device)
}

/// A cable with its devices under the uniform harmonic load: one device ([`Closed`]) or
/// several ([`System`]).
pub trait Response {
    /// Mid-span displacement per unit uniform load (units fL²/T) at ω/ω0 = `freq`, with
    /// cable damping c̄ = c/(mω0).
    fn midspan(&self, freq: f64, cable_damping: f64) -> C;
    /// The bare cable.
    fn cable_model(&self) -> CableModel<f64>;
}

impl Response for Closed<f64> {
    fn midspan(&self, freq: f64, cable_damping: f64) -> C {
        midspan_response(self, freq, cable_damping)
    }
    fn cable_model(&self) -> CableModel<f64> {
        self.model
    }
}

impl Response for System {
    /// The Green's-function form of [`midspan_response`] with p devices: unknowns the
    /// displacements v_j at the devices and the sag's load q,
    /// v(ξ) = (q/κ²)·U(ξ) − Σ_j Z_j·v_j·G(ξ, r_j), q = 1 − λ²∫v (∫G(ξ, r)dξ = U(r)/κ²),
    /// Z_j = πS·N_j/D_j; a (p + 1)×(p + 1) complex system. `cable_damping` is the c̄ used
    /// (the system's own intrinsic damping is what a caller passes by default).
    fn midspan(&self, freq: f64, cable_damping: f64) -> C {
        let s = C::new(0.0, freq.max(1e-9));
        if let Some((xi, ends)) = self.bending {
            // The beam's pieces between the devices ([`BeamField::forced_with`]).
            let kappa2 = (s * s + s * cable_damping).scale(std::f64::consts::PI.powi(2));
            return BeamField::forced_with(kappa2, &device_terms(self, s), xi, ends)
                .map_or(C::new(f64::INFINITY, 0.0), |f| f.at(0.5));
        }
        let (a, k, z) = system_field_matrix(self, s, cable_damping);
        let k2 = k * k;
        let p = self.devices.len();
        let r: Vec<f64> = self.devices.iter().map(|d| d.position).collect();
        type Z = nalgebra::Complex<f64>;
        let n = p + 1;
        let mut rhs = nalgebra::DVector::<Z>::zeros(n);
        rhs[p] = Z::new(1.0, 0.0);
        // Singular only at an undamped resonance, where the response is unbounded.
        let Some(x) = a.lu().solve(&rhs) else {
            return C::new(f64::INFINITY, 0.0);
        };
        let x: Vec<C> = x.iter().map(|v| C::new(v.re, v.im)).collect();
        let mut v = x[p] * shape_u(k, 0.5) / k2;
        for j in 0..p {
            v -= z[j] * x[j] * green(k, 0.5, r[j]);
        }
        v
    }
    fn cable_model(&self) -> CableModel<f64> {
        self.model()
    }
}

/// A peak of |v(L/2)| in a frequency band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// ω/ω0.
    pub freq: f64,
    /// |v(L/2)| in units of fL²/T.
    pub amplitude: f64,
}

pub use crate::numerics::golden_section_max;

/// Local maxima of |v(L/2)| over ω/ω0 in [lo, hi]: a dense scan refined by golden sections.
pub fn peaks(system: &impl Response, cable_damping: f64, lo: f64, hi: f64) -> Vec<Peak> {
    let n = 4000;
    let f = |w: f64| system.midspan(w, cable_damping).abs();
    let xs: Vec<f64> = (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect();
    let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
    let mut out = Vec::new();
    for i in 1..n {
        if ys[i] > ys[i - 1] && ys[i] >= ys[i + 1] {
            let w = golden_section_max(f, xs[i - 1], xs[i + 1], 60);
            out.push(Peak {
                freq: w,
                amplitude: f(w),
            });
        }
    }
    out
}

/// The forced-response summary of the first-mode band: peaks with and without the device.
#[derive(Clone, Debug, PartialEq)]
pub struct FirstModeResponse {
    /// Peaks with the device, by frequency.
    pub peaks: Vec<Peak>,
    /// The bare cable's peak.
    pub bare: Peak,
    /// The largest response with the device in the band (a peak's, or a band edge's when no
    /// resonance is left in the band) over the bare peak.
    pub peak_ratio: f64,
    /// The band searched, ω/ω0.
    pub band: (f64, f64),
}

/// Peaks of the first symmetric mode's band (half to one and a half times its frequency).
pub fn first_mode_response(system: &impl Response, cable_damping: f64) -> FirstModeResponse {
    let model = system.cable_model();
    let first = super::bare::bare_modes(&model, 4)
        .into_iter()
        .find(|m| m.symmetry == super::bare::Symmetry::Symmetric)
        .map_or(1.0, |m| m.freq);
    let band = (0.5 * first, 1.5 * first);
    let bare_system = Closed::new(model, Device::None, 0.5);
    let bare = peaks(&bare_system, cable_damping, band.0, band.1)
        .into_iter()
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .expect("the bare cable resonates in its own band");
    let with = peaks(system, cable_damping, band.0, band.1);
    // The largest response in the band: a peak's, or where the device has moved the
    // resonance out of the band (a stiff spring, a dashpot that pins), the band edges'.
    let edges = [band.0, band.1].map(|w| system.midspan(w, cable_damping).abs());
    let top = with
        .iter()
        .map(|p| p.amplitude)
        .chain(edges)
        .fold(0.0, f64::max);
    FirstModeResponse {
        peak_ratio: top / bare.amplitude,
        peaks: with,
        bare,
        band,
    }
}

#[cfg(test)]
mod tests;
