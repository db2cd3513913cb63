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
use super::characteristic::{CableModel, System};
use super::complex::Complex;
use super::device::Device;
use super::layout::Layout;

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
fn system_matrix(system: &System<f64>, s: C, cable_damping: f64) -> ([[C; 2]; 2], C, C) {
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
fn solve(system: &System<f64>, s: C, cable_damping: f64) -> (C, C, C, C) {
    let (m, k, z) = system_matrix(system, s, cable_damping);
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    // Right-hand side (0, 1).
    let vc = -(m[0][1]) / det;
    let q = m[0][0] / det;
    (vc, q, k, z)
}

fn field(system: &System<f64>, vc: C, q: C, k: C, z: C, xi: f64) -> C {
    q * shape_u(k, xi) / (k * k) - z * vc * green(k, xi, system.position)
}

/// Mid-span displacement per unit uniform load, in units of fL²/T, at ω/ω0 = `freq`
/// (cable damping c̄ = c/(mω0)).
pub fn midspan_response(system: &System<f64>, freq: f64, cable_damping: f64) -> C {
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
fn free_field(system: &System<f64>, s: C) -> FreeField {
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
    Layout(LayoutField),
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
struct LayoutField {
    k: C,
    /// v′(0).
    a: C,
    q: C,
    /// Z_j·v_j, by device in layout order.
    zv: Vec<C>,
    /// v_j.
    v: Vec<C>,
    r: Vec<f64>,
}

impl LayoutField {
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

/// The (p + 2)-square matrix of the shooting form of [`LayoutField`] at S, over the
/// unknowns (a, v_1 … v_p, q): row j defines v_j = v(r_j); row p + 1 is v(1) = 0 and row
/// p + 2 the sag's q + λ²∫v = 0 (∫W = 1 − sinh κ/κ, ∫ of a device's term
/// (cosh(κ(1 − r)) − 1)/κ²). Singular at a root. Also κ and the device terms Z_j.
fn shooting_matrix(
    layout: &Layout,
    s: C,
) -> (nalgebra::DMatrix<nalgebra::Complex<f64>>, C, Vec<C>) {
    type Z = nalgebra::Complex<f64>;
    let z_of = |c: C| Z::new(c.re, c.im);
    let k = kappa(s, layout.intrinsic);
    let k2 = k * k;
    let lambda2 = layout.lambda2;
    let p = layout.devices.len();
    let (r, z): (Vec<f64>, Vec<C>) = device_terms(layout, s).into_iter().unzip();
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

/// The (p + 1)×(p + 1) matrix of the layout's Green's-function system at S with cable
/// damping c̄ = `cable_damping`, with κ and the device terms Z_j.
fn layout_matrix(
    layout: &Layout,
    s: C,
    cable_damping: f64,
) -> (nalgebra::DMatrix<nalgebra::Complex<f64>>, C, Vec<C>) {
    let k = kappa(s, cable_damping);
    let k2 = k * k;
    let lambda2 = layout.lambda2;
    let p = layout.devices.len();
    let (r, z): (Vec<f64>, Vec<C>) = device_terms(layout, s).into_iter().unzip();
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

fn layout_field(layout: &Layout, s: C) -> LayoutField {
    let (m, k, z) = shooting_matrix(layout, s);
    let p = layout.devices.len();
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
    LayoutField {
        k,
        a: null[0],
        q: null[p + 1],
        zv: (0..p).map(|j| z[j] * v[j]).collect(),
        v,
        r: layout.devices.iter().map(|d| d.position).collect(),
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

/// Each device's motion in the mode at root S of `layout`, by index as given.
pub fn layout_motions(layout: &Layout, s: C) -> Vec<DeviceMotion> {
    // The field, and (v_j, Z_j·v_j) at each device in layout order.
    let (free, at_devices): (FreeField, Vec<(C, C)>) = match layout.bending {
        Some((xi, ends)) => {
            let terms = device_terms(layout, s);
            let field = BeamField::free_with(s, layout.intrinsic, &terms, xi, ends);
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
            let field = layout_field(layout, s);
            let at = field
                .v
                .iter()
                .copied()
                .zip(field.zv.iter().copied())
                .collect();
            (FreeField::Layout(field), at)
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
    let mut out: Vec<DeviceMotion> = layout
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

/// The devices' terms (position, Z·L/T = πS·N/D) at S, in layout order.
fn device_terms(layout: &Layout, s: C) -> Vec<(f64, C)> {
    layout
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
            FreeField::Layout(field) => field.at(xi),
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
            FreeField::Layout(field) => {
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

fn string_field(system: &System<f64>, s: C) -> StringField {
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
pub fn mode_shape(system: &System<f64>, s: C, points: usize) -> Vec<C> {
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
pub fn device_participation(system: &System<f64>, s: C) -> f64 {
    participation(system, s, Antinode::Exact)
}

fn participation(system: &System<f64>, s: C, search: Antinode) -> f64 {
    let v = free_field(system, s);
    let (_, anchor) = antinode(&v, s, search);
    let at = v.at(system.position).abs();
    at / anchor.abs().max(at).max(1e-300)
}

/// The device's stroke per unit antinode amplitude in the mode at root S: the relative
/// motion |1 − β|·|v(r1)| of a TMD's mass and the cable (docs/model.md §1), or |v(r1)| for a
/// device to ground, over the largest |v|.
pub fn device_stroke(system: &System<f64>, s: C) -> f64 {
    device_stroke_by(system, s, Antinode::Exact)
}

/// [`device_stroke`] with the antinode searched as `search` says.
pub fn device_stroke_by(system: &System<f64>, s: C, search: Antinode) -> f64 {
    relative_motion(&system.device, s, participation(system, s, search))
}

/// The stroke of `device` in the mode at root S when the cable moves `at_device` where it
/// hangs: |1 − β|·at_device for a TMD, at_device for a device to ground.
pub fn relative_motion(device: &Device<f64>, s: C, at_device: f64) -> f64 {
    device
        .amplitude_ratio(s)
        .map_or(at_device, |b| (C::one() - b).abs() * at_device)
}

/// A cable with its devices under the uniform harmonic load: one device ([`System`]) or
/// several ([`Layout`]).
pub trait Response {
    /// Mid-span displacement per unit uniform load (units fL²/T) at ω/ω0 = `freq`, with
    /// cable damping c̄ = c/(mω0).
    fn midspan(&self, freq: f64, cable_damping: f64) -> C;
    /// The bare cable.
    fn cable_model(&self) -> CableModel<f64>;
}

impl Response for System<f64> {
    fn midspan(&self, freq: f64, cable_damping: f64) -> C {
        midspan_response(self, freq, cable_damping)
    }
    fn cable_model(&self) -> CableModel<f64> {
        self.model
    }
}

impl Response for Layout {
    /// The Green's-function form of [`midspan_response`] with p devices: unknowns the
    /// displacements v_j at the devices and the sag's load q,
    /// v(ξ) = (q/κ²)·U(ξ) − Σ_j Z_j·v_j·G(ξ, r_j), q = 1 − λ²∫v (∫G(ξ, r)dξ = U(r)/κ²),
    /// Z_j = πS·N_j/D_j; a (p + 1)×(p + 1) complex system. `cable_damping` is the c̄ used
    /// (the layout's own intrinsic damping is what a caller passes by default).
    fn midspan(&self, freq: f64, cable_damping: f64) -> C {
        let s = C::new(0.0, freq.max(1e-9));
        if let Some((xi, ends)) = self.bending {
            // The beam's pieces between the devices ([`BeamField::forced_with`]).
            let kappa2 = (s * s + s * cable_damping).scale(std::f64::consts::PI.powi(2));
            return BeamField::forced_with(kappa2, &device_terms(self, s), xi, ends)
                .map_or(C::new(f64::INFINITY, 0.0), |f| f.at(0.5));
        }
        let (a, k, z) = layout_matrix(self, s, cable_damping);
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
    let bare_system = System::new(model, Device::None, 0.5);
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
mod tests {
    use super::*;

    #[test]
    fn one_device_layout_motions_are_the_one_device_mode_shapes() {
        use crate::model::network::Network;
        let tmd = Device::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 0.97,
            damping_ratio: 0.08,
        };
        let cases = [
            (0.0, tmd, Network::tmd(0.02, 0.97, 0.08), 0.3),
            (1.5, tmd, Network::tmd(0.02, 0.97, 0.08), 0.45),
            (
                0.7,
                Device::Viscous { coef: 0.8 },
                Network::Dashpot(0.8),
                0.04,
            ),
        ];
        use crate::model::beam::Ends;
        // The beam's with one device (the pieces' field, [`BeamField::free_with`], against
        // the one-device mode shape).
        let beams = [
            (
                Some((50.0, Ends::Clamped)),
                tmd,
                Network::tmd(0.02, 0.97, 0.08),
                0.3,
            ),
            (
                Some((200.0, Ends::Hinged)),
                Device::Viscous { coef: 0.8 },
                Network::Dashpot(0.8),
                0.03,
            ),
        ];
        let cases = cases.map(|(l, d, n, r)| (l, None, d, n, r));
        let beams = beams.map(|(b, d, n, r)| (0.0, b, d, n, r));
        // With intrinsic damping too (c̄ = 0.05, exaggerated: mode 1's ζ 2.5 %).
        let all = cases.into_iter().chain(beams);
        for ((lambda2, bending, device, network, position), c_bar) in
            all.flat_map(|c| [(c.clone(), 0.0), (c, 0.05)])
        {
            let model = CableModel::with_bending(lambda2, bending).unwrap();
            let sys = System::new(model, device, position).with_intrinsic(c_bar);
            let mut layout = Layout::new(lambda2, c_bar, vec![(position, network)]).unwrap();
            if let Some((xi, ends)) = bending {
                layout = layout.with_bending(xi, ends).unwrap();
            }
            let spectrum = crate::roots::solve_modes(&sys, 3);
            assert!(spectrum.verified);
            for n in 1..=3 {
                let s = spectrum.cable(n).unwrap().s.unwrap();
                let m = layout_motions(&layout, s)[0];
                let (part, stroke) = (device_participation(&sys, s), device_stroke(&sys, s));
                assert!(
                    (m.participation - part).abs() < 1e-7,
                    "{n}: {m:?} vs {part}"
                );
                assert!((m.stroke - stroke).abs() < 1e-7, "{n}: {m:?} vs {stroke}");
                let z = device_term(&device, s).abs();
                assert!((m.force - z * part).abs() < 1e-7 * (1.0 + z), "{n}: {m:?}");
            }
        }
    }

    #[test]
    fn devices_at_a_node_do_not_move_and_participation_never_exceeds_one() {
        // Random layouts (fixed seed) of 1–3 devices on the string and the sagging cable,
        // half of them at exact binary fractions of the span (1/2, 1/4, 3/4, 1/8, …). In every
        // cable mode the participation is at most 1. Where every device sits at a node of the
        // bare cable's mode n (n even with sag: its antisymmetric modes, which the sag term
        // does not touch), the bare root S = n·i is a root of the layout and the devices
        // stand still in it. Independent checks of the shooting field: one device against
        // the one-device closed form (sag included), several on the string against the
        // hinged tensioned beam of ξ = 10⁵ (the compound-matrix pieces, a different
        // formulation), within the beam's O(1/ξ).
        use crate::model::beam::Ends;
        use crate::model::network::Network;
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let fractions = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];
        let mut node_modes = 0;
        for case in 0..60 {
            let p = 1 + (uniform() * 3.0) as usize;
            let lambda2 = if case % 2 == 0 {
                0.0
            } else {
                0.5 + 4.0 * uniform()
            };
            let at_fractions = case % 4 < 2;
            let mut taken: Vec<f64> = Vec::new();
            let devices: Vec<(f64, Device<f64>)> = (0..p)
                .map(|_| {
                    let r = loop {
                        let r = if at_fractions {
                            fractions[(uniform() * fractions.len() as f64) as usize]
                        } else {
                            0.02 + 0.96 * uniform()
                        };
                        if taken.iter().all(|t| (t - r).abs() > 0.01) {
                            taken.push(r);
                            break r;
                        }
                    };
                    let device = if uniform() < 0.5 {
                        Device::Tmd {
                            mass_ratio: 0.01 + 0.05 * uniform(),
                            freq_ratio: 0.8 + 0.4 * uniform(),
                            damping_ratio: 0.02 + 0.2 * uniform(),
                        }
                    } else {
                        Device::Viscous {
                            coef: 0.05 + 2.0 * uniform(),
                        }
                    };
                    (r, device)
                })
                .collect();
            let networks = devices
                .iter()
                .map(|&(r, d)| match d {
                    Device::Tmd {
                        mass_ratio,
                        freq_ratio,
                        damping_ratio,
                    } => (r, Network::tmd(mass_ratio, freq_ratio, damping_ratio)),
                    Device::Viscous { coef } => (r, Network::Dashpot(coef)),
                    _ => unreachable!("drawn above"),
                })
                .collect();
            let layout = Layout::new(lambda2, 0.0, networks).unwrap();
            let spectrum = crate::roots::solve_modes(&layout, 6);
            for n in 1..=6 {
                let Some(s) = spectrum.cable(n).and_then(|m| m.s) else {
                    continue;
                };
                for m in layout_motions(&layout, s) {
                    assert!(
                        m.participation <= 1.0 + 1e-12,
                        "case {case} mode {n}: {m:?}"
                    );
                }
            }
            // A bare mode with every device at one of its nodes.
            for n in 2..=8usize {
                let nodes = devices.iter().all(|(r, _)| (r * n as f64).fract() == 0.0);
                if !nodes || (lambda2 > 0.0 && n % 2 == 1) {
                    continue;
                }
                let s = C::new(0.0, n as f64);
                let f = layout.characteristic(s).f.abs();
                assert!(f < 1e-9, "case {case}: F({n}i) = {f}");
                for m in layout_motions(&layout, s) {
                    assert!(m.participation < 1e-9, "case {case} mode {n}: {m:?}");
                    assert!(
                        m.stroke < 1e-9 && m.force < 1e-9,
                        "case {case} mode {n}: {m:?}"
                    );
                }
                node_modes += 1;
            }
            // Independent fields.
            let roots: Vec<C> = (1..=4)
                .filter_map(|n| spectrum.cable(n).and_then(|m| m.s))
                .collect();
            if p == 1 {
                let (r, device) = devices[0];
                let sys = System::new(CableModel::with_bending(lambda2, None).unwrap(), device, r);
                for &s in &roots {
                    let m = layout_motions(&layout, s)[0];
                    let want = device_participation(&sys, s);
                    assert!(
                        (m.participation - want).abs() < 1e-7,
                        "case {case} at {s:?}: {m:?} vs {want}"
                    );
                }
            } else if lambda2 == 0.0 {
                let beam = layout.clone().with_bending(1e5, Ends::Hinged).unwrap();
                for &s in &roots {
                    // The beam's root beside the string's.
                    let sb = crate::roots::newton(
                        &beam,
                        s,
                        &crate::roots::Deflation::none(),
                        &crate::roots::NewtonOptions::reference(),
                    );
                    assert!(sb.converged, "case {case}: the beam's root near {s:?}");
                    for (a, b) in layout_motions(&layout, s)
                        .iter()
                        .zip(layout_motions(&beam, sb.s))
                    {
                        assert!(
                            (a.participation - b.participation).abs() < 1e-3,
                            "case {case} at {s:?}: {a:?} vs {b:?}"
                        );
                    }
                }
            }
        }
        assert!(node_modes > 10, "{node_modes}");
    }

    /// The hinged tensioned beam's sine Galerkin model with point devices: the sines are its
    /// own modes (stiffness λ_k = (kπ)² + (kπ)⁴/ξ²), so the devices' coupling is the only
    /// approximation; with N terms the point-force error falls like 1/N³. Returns
    /// (1/2)(λ_k + κ²) per k and the sines at the device points.
    fn hinged_galerkin(kappa2: C, xi: f64, r: &[f64], n: usize) -> (Vec<C>, Vec<Vec<f64>>) {
        let pi = std::f64::consts::PI;
        let diag = (1..=n)
            .map(|k| {
                let kp = k as f64 * pi;
                (kappa2 + kp * kp + kp.powi(4) / (xi * xi)).scale(0.5)
            })
            .collect();
        let sines = r
            .iter()
            .map(|&x| (1..=n).map(|k| (k as f64 * pi * x).sin()).collect())
            .collect();
        (diag, sines)
    }

    /// The p×p matrix M = I + G·diag(Z) of the Galerkin model at the device points (G_ij =
    /// Σ_k φ_k(r_i)φ_k(r_j)/d_k) and the load's displacements there, g_i = Σ_k φ_k(r_i)·b_k/d_k
    /// (b_k = ∫φ_k): M·v(r) = g.
    fn galerkin_point_system(diag: &[C], sines: &[Vec<f64>], z: &[C]) -> (Vec<Vec<C>>, Vec<C>) {
        let p = sines.len();
        let mut m = vec![vec![C::zero(); p]; p];
        let mut g_load = vec![C::zero(); p];
        for (k0, d) in diag.iter().enumerate() {
            let inv = d.recip();
            for i in 0..p {
                g_load[i] += inv.scale(sines[i][k0] * sine_load(k0 + 1));
                for j in 0..p {
                    m[i][j] += inv.scale(sines[i][k0] * sines[j][k0]) * z[j];
                }
            }
        }
        for (i, row) in m.iter_mut().enumerate() {
            row[i] += C::one();
        }
        (m, g_load)
    }

    /// ∫₀¹ sin(kπx) dx: 2/(kπ) for odd k, 0 for even.
    fn sine_load(k: usize) -> f64 {
        if k.is_multiple_of(2) {
            0.0
        } else {
            2.0 / (k as f64 * std::f64::consts::PI)
        }
    }

    fn to_matrix(m: &[Vec<C>]) -> nalgebra::DMatrix<nalgebra::Complex<f64>> {
        let p = m.len();
        nalgebra::DMatrix::from_fn(p, p, |i, j| nalgebra::Complex::new(m[i][j].re, m[i][j].im))
    }

    #[test]
    fn several_devices_on_the_hinged_beam_agree_with_its_sine_galerkin_model() {
        // Response at mid-span and the devices' motions in the modes, from the beam's pieces
        // (beam_field.rs), against the sine Galerkin model (an independent discretisation):
        // v = Σ a_k sin(kπx) with (λ_k + κ²)/2·a_k + Σ_j Z_j φ_k(r_j)·v(r_j) = ∫φ_k.
        use crate::model::beam::Ends;
        use crate::model::network::Network;
        let pi = std::f64::consts::PI;
        let n = 4000;
        let sets = [
            vec![
                (0.03, Network::viscous(2.0, None, None)),
                (0.4, Network::tmd(0.02, 0.97, 0.08)),
            ],
            vec![
                (0.05, Network::viscous(1.0, Some(3.0), None)),
                (0.3, Network::tmd(0.01, 1.9, 0.1)),
                (0.96, Network::viscous(4.0, None, Some(50.0))),
            ],
        ];
        // ξ = 60 with intrinsic damping c̄ = 0.05 (κ² = π²(S² + c̄S) in both).
        for (xi, c_bar) in [(20.0, 0.0), (60.0, 0.0), (60.0, 0.05)] {
            for set in &sets {
                let layout = Layout::new(0.0, c_bar, set.clone())
                    .unwrap()
                    .with_bending(xi, Ends::Hinged)
                    .unwrap();
                let r: Vec<f64> = layout.devices.iter().map(|d| d.position).collect();
                let terms = |s: C| -> Vec<C> {
                    layout
                        .devices
                        .iter()
                        .map(|d| s.scale(pi) * d.ratio.x(s))
                        .collect()
                };
                for freq in [0.5, 0.97, 1.6, 2.3] {
                    let s = C::new(0.0, freq);
                    let kappa2 = (s * s + s.scale(c_bar)).scale(pi * pi);
                    let (diag, sines) = hinged_galerkin(kappa2, xi, &r, n);
                    let z = terms(s);
                    let (m, g_load) = galerkin_point_system(&diag, &sines, &z);
                    // v(r) = g_load − G·Z·v(r): solve for v at the devices, then mid-span.
                    let rhs = nalgebra::DVector::from_iterator(
                        r.len(),
                        g_load.iter().map(|g| nalgebra::Complex::new(g.re, g.im)),
                    );
                    let y = to_matrix(&m).lu().solve(&rhs).unwrap();
                    let mut mid = C::zero();
                    for (k0, d) in diag.iter().enumerate() {
                        let k = k0 + 1;
                        let load = sine_load(k);
                        let mut force = C::zero();
                        for j in 0..r.len() {
                            force += z[j] * C::new(y[j].re, y[j].im).scale(sines[j][k0]);
                        }
                        mid += ((C::real(load) - force) / *d).scale((k as f64 * pi * 0.5).sin());
                    }
                    let ours = layout.midspan(freq, c_bar);
                    assert!(
                        (ours - mid).abs() < 1e-8 * mid.abs(),
                        "ξ {xi} {} devices ω {freq}: {ours:?} vs {mid:?}",
                        r.len()
                    );
                }
                // The modes: the Galerkin point matrix is singular at the layout's roots, and
                // its null vector is the devices' displacements.
                let spectrum = crate::roots::solve_modes(&layout, 3);
                assert!(spectrum.verified);
                for mode in 1..=3 {
                    let s = spectrum.cable(mode).unwrap().s.unwrap();
                    let kappa2 = (s * s + s.scale(c_bar)).scale(pi * pi);
                    let (diag, sines) = hinged_galerkin(kappa2, xi, &r, n);
                    let z = terms(s);
                    let (m, _) = galerkin_point_system(&diag, &sines, &z);
                    let svd = to_matrix(&m).svd(false, true);
                    let (k, smallest) = svd
                        .singular_values
                        .iter()
                        .enumerate()
                        .min_by(|a, b| a.1.total_cmp(b.1))
                        .unwrap();
                    let largest = svd.singular_values.max();
                    assert!(
                        smallest / largest < 1e-7,
                        "ξ {xi} mode {mode}: σ_min {smallest}"
                    );
                    let null: Vec<C> = (0..r.len())
                        .map(|j| {
                            let v = svd.v_t.as_ref().unwrap()[(k, j)].conj();
                            C::new(v.re, v.im)
                        })
                        .collect();
                    let motions = layout_motions(&layout, s);
                    // Ratios to the device that moves most (motions are by index as given,
                    // the null vector in layout order: the sets are given in position order).
                    let top = (0..r.len())
                        .max_by(|&a, &b| null[a].abs().total_cmp(&null[b].abs()))
                        .unwrap();
                    for j in 0..r.len() {
                        let want = null[j].abs() / null[top].abs();
                        let got = motions[j].participation / motions[top].participation;
                        assert!(
                            (got - want).abs() < 1e-8,
                            "ξ {xi} mode {mode} device {j}: {got} vs {want}"
                        );
                        let force = (z[j] * null[j]).abs() / null[top].abs();
                        let got = motions[j].force / motions[top].participation;
                        assert!(
                            (got - force).abs() < 1e-8 * (1.0 + force),
                            "ξ {xi} mode {mode} device {j} force: {got} vs {force}"
                        );
                    }
                }
            }
        }
    }

    fn tmd(position: f64) -> System<f64> {
        System::new(
            CableModel::Taut,
            Device::Tmd {
                mass_ratio: 0.02,
                freq_ratio: 1.0,
                damping_ratio: 0.1,
            },
            position,
        )
    }

    #[test]
    fn the_beam_s_free_field_by_lu_is_its_smallest_singular_vector() {
        use crate::model::beam::Ends;
        use crate::roots::solve_modes;
        let mut compared = 0;
        for (xi, ends, position) in [
            (10.0, Ends::Clamped, 0.3),
            (80.0, Ends::Hinged, 0.05),
            (400.0, Ends::Clamped, 0.5),
        ] {
            let sys = System::new(
                CableModel::Beam { xi, ends },
                Device::Tmd {
                    mass_ratio: 0.02,
                    freq_ratio: 1.0,
                    damping_ratio: 0.1,
                },
                position,
            );
            for m in solve_modes(&sys, 4).modes.iter() {
                let Some(s) = m.s else { continue };
                let zd = device_term(&sys.device, s);
                let (lu, svd) = (
                    BeamField::free(s, zd, position, xi, ends),
                    BeamField::free_by_svd(s, zd, position, xi, ends),
                );
                // Same shape up to a complex factor: compare at 41 stations after fixing the
                // factor at the largest station.
                let (a, b) = (lu.stations(40), svd.stations(40));
                let k = (0..=40)
                    .max_by(|&i, &j| b[i].abs().total_cmp(&b[j].abs()))
                    .unwrap();
                let f = b[k] / a[k];
                for i in 0..=40 {
                    assert!(
                        (a[i] * f - b[i]).abs() <= 1e-7 * b[k].abs(),
                        "ξ = {xi}, S = {s:?}, station {i}: {:?} vs {:?}",
                        a[i] * f,
                        b[i]
                    );
                }
                compared += 1;
            }
        }
        assert!(compared >= 12, "{compared}");
    }

    #[test]
    fn static_limit_is_f_l2_over_8t() {
        // At ω/ω0 = 1e-3 the dynamic correction is of order 1e-6 relative.
        for model in [CableModel::Taut, CableModel::Sag { lambda2: 1e-9 }] {
            let sys = System::new(model, Device::None, 0.3);
            let v = midspan_response(&sys, 1e-3, 0.0);
            assert!((v.re - 0.125).abs() < 1e-6 && v.im.abs() < 1e-9, "{v:?}");
        }
        // Sag stiffens the cable against a uniform load: λ² → ∞ leaves almost nothing.
        let stiff = System::new(CableModel::Sag { lambda2: 1e6 }, Device::None, 0.3);
        assert!(midspan_response(&stiff, 1e-3, 0.0).abs() < 1e-4);
    }

    #[test]
    fn section_6_5_peaks_of_the_mid_span_tmd() {
        // Dissertation §6.5: μ = 0.02, η = 0.1, ν = 1, c̄ = 0.01 at mid-span: the device cuts
        // the peak to 9.12 % and splits it at 58.38 and 69.30 rad/s of ω1 = 64.01 rad/s.
        let r = first_mode_response(&tmd(0.5), 0.01);
        assert!(
            (r.peak_ratio - 0.0912).abs() < 0.003,
            "peak ratio {}",
            r.peak_ratio
        );
        let freqs: Vec<f64> = r.peaks.iter().map(|p| p.freq).collect();
        assert_eq!(freqs.len(), 2, "{freqs:?}");
        assert!(
            (freqs[0] - 58.38 / 64.01).abs() < 0.005 && (freqs[1] - 69.30 / 64.01).abs() < 0.005,
            "{freqs:?}"
        );
        assert!((r.bare.freq - 1.0).abs() < 1e-3);
    }

    #[test]
    fn mode_shapes_agree_with_the_galerkin_eigenvectors_at_the_device() {
        // v(r1)/max|v| of a sagging cable's first mode with a TMD, against the Galerkin model's
        // eigenvector (independent discretisation).
        use crate::roots::solve_modes;
        let sys = System::new(
            CableModel::Sag { lambda2: 5.0 },
            Device::Tmd {
                mass_ratio: 0.02,
                freq_ratio: 1.2,
                damping_ratio: 0.15,
            },
            0.3,
        );
        let s = solve_modes(&sys, 3).cable(1).unwrap().s.unwrap();
        let shape = mode_shape(&sys, s, 1000);
        let at_device = shape[300].abs();
        assert!((device_participation(&sys, s) - at_device).abs() < 1e-12);
        let reference = crate::model::galerkin::galerkin_mode_ratio(&sys, s, 160, 0.3);
        assert!(
            (at_device - reference).abs() < 1e-4,
            "{at_device} vs {reference}"
        );
    }

    #[test]
    fn response_agrees_with_the_galerkin_model() {
        // Complex mid-span response across the first two modes' band, TMD on a sagging cable
        // and dashpot on a taut one, against the independent Galerkin discretisation.
        let systems = [
            System::new(
                CableModel::Sag { lambda2: 3.0 },
                Device::Tmd {
                    mass_ratio: 0.03,
                    freq_ratio: 1.1,
                    damping_ratio: 0.12,
                },
                0.35,
            ),
            System::new(CableModel::Taut, Device::Viscous { coef: 0.8 }, 0.05),
        ];
        for sys in &systems {
            for i in 1..=60 {
                let w = 0.05 * i as f64;
                let closed = midspan_response(sys, w, 0.01);
                let galerkin = crate::model::galerkin::galerkin_midspan_response(sys, w, 0.01, 200);
                let err = (closed - galerkin).abs() / closed.abs().max(1e-3);
                assert!(err < 1e-5, "ω/ω0 = {w}: {closed:?} vs {galerkin:?}");
            }
        }
    }

    #[test]
    fn mode_shape_of_a_bare_mode_is_a_sine() {
        let sys = System::new(CableModel::Taut, Device::None, 0.3);
        let shape = mode_shape(&sys, C::new(0.0, 2.0), 100);
        for (i, v) in shape.iter().enumerate() {
            let expect = (2.0 * std::f64::consts::PI * i as f64 / 100.0).sin().abs();
            assert!(
                (v.abs() - expect).abs() < 1e-6,
                "ξ = {}: {} vs {expect}",
                i as f64 / 100.0,
                v.abs()
            );
        }
    }
}
