//! Linear devices as networks of ideal elements between the cable point and ground
//! (docs/model.md §9): springs, dashpots and inerters (a mass hung on the cable is a grounded
//! inerter), combined in series and in parallel, each network reduced to its nondimensional
//! impedance X(S) = N(S)/D(S) as two real polynomials.
//!
//! Elements, nondimensional (T the tension, m the mass per length, L the length, ω0 the
//! taut fundamental): spring k̄ = kL/T → X = k̄/(πS); dashpot ξ = c/(2mLω0) → X = 2πξ;
//! inerter b̄ = b/(mL) → X = b̄πS. Parallel elements add X; series elements add 1/X.

use super::complex::Complex;
pub use crate::model::limits::{
    MAX_NETWORK_DEGREE as MAX_DEGREE, MAX_NETWORK_DEPTH as MAX_DEPTH,
    MAX_NETWORK_ELEMENTS as MAX_ELEMENTS,
};
use std::f64::consts::PI;

/// A real polynomial in S, coefficients from the constant term up.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly(pub Vec<f64>);

impl Poly {
    /// The constant c.
    pub fn constant(c: f64) -> Self {
        Poly(vec![c])
    }

    /// c·S.
    pub fn linear(c: f64) -> Self {
        Poly(vec![0.0, c])
    }

    fn trimmed(mut self) -> Self {
        while self.0.len() > 1 && self.0.last() == Some(&0.0) {
            self.0.pop();
        }
        if self.0.is_empty() {
            self.0.push(0.0);
        }
        self
    }

    /// Whether every coefficient is zero.
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|&c| c == 0.0)
    }

    /// The degree (0 for a constant, also for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.0.iter().rposition(|&c| c != 0.0).unwrap_or(0)
    }

    /// The order of the zero at S = 0 (the index of the first non-zero coefficient).
    pub fn order_at_zero(&self) -> usize {
        self.0.iter().position(|&c| c != 0.0).unwrap_or(0)
    }

    /// The sum.
    pub fn add(&self, o: &Poly) -> Poly {
        let n = self.0.len().max(o.0.len());
        let at = |p: &Poly, i: usize| p.0.get(i).copied().unwrap_or(0.0);
        Poly((0..n).map(|i| at(self, i) + at(o, i)).collect()).trimmed()
    }

    /// The product.
    pub fn mul(&self, o: &Poly) -> Poly {
        let mut out = vec![0.0; self.0.len() + o.0.len() - 1];
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in o.0.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly(out).trimmed()
    }

    /// c·p.
    pub fn scale(&self, c: f64) -> Poly {
        Poly(self.0.iter().map(|a| a * c).collect()).trimmed()
    }

    /// p(S) and p'(S) (Horner).
    #[inline]
    pub fn eval(&self, s: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
        let mut v = Complex::zero();
        let mut d = Complex::zero();
        for &c in self.0.iter().rev() {
            d = d * s + v;
            v = v * s + Complex::real(c);
        }
        (v, d)
    }

    /// The roots, by the Aberth–Ehrlich iteration (all at once; a bounded number of sweeps,
    /// so that multiple roots, which converge only linearly, cannot stall it: they come out
    /// to about ε^(1/m)); none for a constant.
    pub fn roots(&self) -> Vec<Complex<f64>> {
        let n = self.degree();
        if n == 0 {
            return Vec::new();
        }
        let c = &self.0[..=n];
        // Start on a circle of the roots' geometric-mean radius, off any symmetry axis.
        let lowest = c.iter().find(|x| **x != 0.0).map_or(1.0, |x| x.abs());
        let radius = (lowest / c[n].abs()).powf(1.0 / n as f64).clamp(1e-3, 1e6);
        let mut z: Vec<Complex<f64>> = (0..n)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * (k as f64 + 0.25) / n as f64 + 0.4;
                Complex::new(t.cos(), t.sin()).scale(radius)
            })
            .collect();
        for _ in 0..ROOT_SWEEPS {
            let mut largest = 0.0f64;
            for i in 0..n {
                let (v, d) = self.eval(z[i]);
                if v == Complex::zero() {
                    continue;
                }
                let ratio = v / d;
                let mut sum = Complex::zero();
                for (j, &w) in z.iter().enumerate() {
                    if j != i {
                        sum += (z[i] - w).recip();
                    }
                }
                let step = ratio / (Complex::one() - ratio * sum);
                if step.is_finite() {
                    z[i] -= step;
                    largest = largest.max(step.abs() / z[i].abs().max(1e-300));
                }
            }
            if largest < 1e-15 {
                break;
            }
        }
        z
    }

    /// The largest |coefficient|.
    fn norm(&self) -> f64 {
        self.0.iter().fold(0.0, |m, c| m.max(c.abs()))
    }

    /// Quotient and remainder of p by d (d not zero).
    fn div_rem(&self, d: &Poly) -> (Poly, Poly) {
        let (n, m) = (self.degree(), d.degree());
        if n < m {
            return (Poly::constant(0.0), self.clone());
        }
        let mut rem = self.0[..=n].to_vec();
        let mut quotient = vec![0.0; n - m + 1];
        for k in (0..=n - m).rev() {
            let q = rem[k + m] / d.0[m];
            quotient[k] = q;
            for (j, dj) in d.0[..=m].iter().enumerate() {
                rem[k + j] -= q * dj;
            }
        }
        rem.truncate(m.max(1));
        (Poly(quotient).trimmed(), Poly(rem).trimmed())
    }

    /// The greatest common divisor of two polynomials by Euclid's algorithm, a remainder
    /// below [`GCD_TOLERANCE`] of its dividend counting as zero (exact repeated factors, as
    /// series of identical branches make, leave only rounding there).
    fn gcd(&self, other: &Poly) -> Poly {
        let (mut a, mut b) = (self.clone(), other.clone());
        if a.degree() < b.degree() {
            std::mem::swap(&mut a, &mut b);
        }
        while !b.is_zero() && b.degree() > 0 {
            let (_, r) = a.div_rem(&b);
            if r.norm() <= GCD_TOLERANCE * a.norm().max(b.norm()) {
                return b;
            }
            a = b;
            b = r;
        }
        Poly::constant(1.0)
    }
}

/// Sweeps of the root iteration at most (quadratic convergence needs a few dozen; a multiple
/// root converges linearly and stops here).
const ROOT_SWEEPS: usize = 400;
/// A remainder of Euclid's algorithm this small against its dividend counts as zero.
const GCD_TOLERANCE: f64 = 1e-10;

/// N(S)/D(S) of one network, reduced (no common factor) and with D monic.
#[derive(Clone, Debug, PartialEq)]
pub struct Ratio {
    /// N.
    pub n: Poly,
    /// D.
    pub d: Poly,
}

impl Ratio {
    fn parallel(a: &Ratio, b: &Ratio) -> Ratio {
        Ratio {
            n: a.n.mul(&b.d).add(&b.n.mul(&a.d)),
            d: a.d.mul(&b.d),
        }
    }

    fn series(a: &Ratio, b: &Ratio) -> Ratio {
        Ratio {
            n: a.n.mul(&b.n),
            d: a.n.mul(&b.d).add(&b.n.mul(&a.d)),
        }
    }

    /// The ratio with the factors N and D share removed (powers of S exactly, the rest by
    /// their greatest common divisor), and D monic.
    fn reduced(self) -> Ratio {
        let k = self.n.order_at_zero().min(self.d.order_at_zero());
        let strip = |p: &Poly| Poly(p.0[k.min(p.0.len() - 1)..].to_vec()).trimmed();
        let (mut n, mut d) = (strip(&self.n), strip(&self.d));
        let g = n.gcd(&d);
        if g.degree() > 0 {
            n = n.div_rem(&g).0;
            d = d.div_rem(&g).0;
        }
        let lead = d.0[d.degree()];
        Ratio {
            n: n.scale(1.0 / lead),
            d: d.scale(1.0 / lead),
        }
    }

    /// N, D and their S-derivatives at `s`.
    #[inline]
    pub fn eval(&self, s: Complex<f64>) -> super::device::Impedance<f64> {
        let (n, dn) = self.n.eval(s);
        let (d, dd) = self.d.eval(s);
        super::device::Impedance { n, d, dn, dd }
    }

    /// X(S) = N/D.
    pub fn x(&self, s: Complex<f64>) -> Complex<f64> {
        self.n.eval(s).0 / self.d.eval(s).0
    }
}

/// A network of ideal elements, nondimensional (module docs).
#[derive(Clone, Debug, PartialEq)]
pub enum Network {
    /// A spring, k̄ = kL/T (may be negative: a negative-stiffness element).
    Spring(f64),
    /// A dashpot, ξ = c/(2mLω0).
    Dashpot(f64),
    /// An inerter (or a mass on the cable side of a grounded branch), b̄ = b/(mL).
    Inerter(f64),
    /// Elements in series, from the cable to ground.
    Series(Vec<Network>),
    /// Elements in parallel.
    Parallel(Vec<Network>),
}

/// Why a network cannot be a device.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// An element value is NaN or infinite.
    #[error("{element} = {value} is not a finite number")]
    NotFinite {
        /// The element.
        element: &'static str,
        /// Its value.
        value: f64,
    },
    /// A dashpot or inerter with a negative value (a negative mass).
    #[error("{element} = {value} is negative (only springs may be)")]
    Negative {
        /// The element.
        element: &'static str,
        /// Its value.
        value: f64,
    },
    /// A series or parallel group with no elements.
    #[error("an empty {0} group")]
    Empty(&'static str),
    /// The network transmits no force: an open circuit (a zero element in series).
    #[error("the network has no path to ground (it transmits no force)")]
    NoPath,
    /// The network has infinite impedance at every frequency: a rigid support.
    #[error("the network is rigid (infinite impedance): the point would be a support")]
    Rigid,
    /// Too many elements, too deep, or of too high a degree.
    #[error("{0}")]
    TooLarge(String),
}

impl Network {
    /// A TMD (mass M = μmL on a spring and a dashpot): series(parallel(k̄, ξ), b̄) with
    /// k̄ = μπ²ν², ξ = μην, b̄ = μ. Its X is docs/model.md §2's μπS(2ηνS + ν²)/(S² + 2ηνS + ν²).
    pub fn tmd(mass_ratio: f64, freq_ratio: f64, damping_ratio: f64) -> Network {
        let (mu, nu, eta) = (mass_ratio, freq_ratio, damping_ratio);
        Network::Series(vec![
            Network::Parallel(vec![
                Network::Spring(mu * PI * PI * nu * nu),
                Network::Dashpot(mu * eta * nu),
            ]),
            Network::Inerter(mu),
        ])
    }

    /// The elements (k̄, ξ, b̄) of a network of [`Network::tmd`]'s shape (a TMD, or a tuned
    /// inerter, [`Network::inerter`]): series(parallel(spring, dashpot), inerter). `None` for
    /// any other shape.
    pub fn tmd_elements(&self) -> Option<(f64, f64, f64)> {
        let Network::Series(parts) = self else {
            return None;
        };
        let [Network::Parallel(inner), Network::Inerter(b)] = parts.as_slice() else {
            return None;
        };
        let [Network::Spring(k), Network::Dashpot(c)] = inner.as_slice() else {
            return None;
        };
        Some((*k, *c, *b))
    }

    /// A viscous damper ξ, with a spring k̄_p in parallel (negative: a negative-stiffness
    /// damper) and the pair on a support of stiffness k̄_s in series: series(parallel(ξ,
    /// k̄_p), k̄_s). `None` leaves a spring out.
    /// A zero coefficient without a parallel spring is the idle dashpot alone (on a support it
    /// would be an open circuit: it transmits nothing either way).
    pub fn viscous(coef: f64, parallel: Option<f64>, support: Option<f64>) -> Network {
        if coef == 0.0 && parallel.is_none() {
            return Network::Dashpot(0.0);
        }
        let mut core = Network::Dashpot(coef);
        if let Some(k) = parallel {
            core = Network::Parallel(vec![core, Network::Spring(k)]);
        }
        match support {
            Some(k) => Network::Series(vec![core, Network::Spring(k)]),
            None => core,
        }
    }

    /// A tuned inerter damper, grounded: series(parallel(k, c), inerter b), with b̄ = b/(mL),
    /// ν = √(k/b)/ω0 and η = c/(2bω_d) (the TMD's algebra with the mass replaced by the
    /// inertance).
    pub fn inerter(inertance_ratio: f64, freq_ratio: f64, damping_ratio: f64) -> Network {
        Network::tmd(inertance_ratio, freq_ratio, damping_ratio)
    }

    /// The number of elements.
    pub fn elements(&self) -> usize {
        match self {
            Network::Series(v) | Network::Parallel(v) => v.iter().map(Network::elements).sum(),
            _ => 1,
        }
    }

    /// How deep groups nest (0 for one element).
    pub fn depth(&self) -> usize {
        match self {
            Network::Series(v) | Network::Parallel(v) => {
                1 + v.iter().map(Network::depth).max().unwrap_or(0)
            }
            _ => 0,
        }
    }

    /// Checks the size and the element values.
    pub fn check(&self) -> Result<(), NetworkError> {
        if self.elements() > MAX_ELEMENTS {
            return Err(NetworkError::TooLarge(format!(
                "{} elements: at most {MAX_ELEMENTS} in one device",
                self.elements()
            )));
        }
        if self.depth() > MAX_DEPTH {
            return Err(NetworkError::TooLarge(format!(
                "groups nested {} deep: at most {MAX_DEPTH}",
                self.depth()
            )));
        }
        self.check_values()
    }

    fn check_values(&self) -> Result<(), NetworkError> {
        let value = |element: &'static str, v: f64, signed: bool| {
            if !v.is_finite() {
                Err(NetworkError::NotFinite { element, value: v })
            } else if v < 0.0 && !signed {
                Err(NetworkError::Negative { element, value: v })
            } else {
                Ok(())
            }
        };
        match self {
            Network::Spring(k) => value("spring", *k, true),
            Network::Dashpot(c) => value("dashpot", *c, false),
            Network::Inerter(b) => value("inerter", *b, false),
            Network::Series(v) if v.is_empty() => Err(NetworkError::Empty("series")),
            Network::Parallel(v) if v.is_empty() => Err(NetworkError::Empty("parallel")),
            Network::Series(v) | Network::Parallel(v) => {
                v.iter().try_for_each(Network::check_values)
            }
        }
    }

    fn raw_ratio(&self) -> Ratio {
        match self {
            Network::Spring(k) => Ratio {
                n: Poly::constant(*k),
                d: Poly::linear(PI),
            },
            Network::Dashpot(c) => Ratio {
                n: Poly::constant(2.0 * PI * c),
                d: Poly::constant(1.0),
            },
            Network::Inerter(b) => Ratio {
                n: Poly::linear(PI * b),
                d: Poly::constant(1.0),
            },
            Network::Series(v) => fold(v, Ratio::series),
            Network::Parallel(v) => fold(v, Ratio::parallel),
        }
    }

    /// N/D, reduced; an error for a network that is no device.
    pub fn ratio(&self) -> Result<Ratio, NetworkError> {
        self.check()?;
        if *self == Network::Dashpot(0.0) {
            // An idle dashpot (a viscous device at the bottom of its range, 0): no force, the
            // bare cable at that point.
            return Ok(Ratio {
                n: Poly::constant(0.0),
                d: Poly::constant(1.0),
            });
        }
        let r = self.raw_ratio();
        if r.n.is_zero() {
            return Err(NetworkError::NoPath);
        }
        if r.d.is_zero() {
            return Err(NetworkError::Rigid);
        }
        if r.n.degree().max(r.d.degree()) > 2 * MAX_DEGREE {
            return Err(NetworkError::TooLarge(format!(
                "its impedance has degree {}: at most {MAX_DEGREE}",
                r.n.degree().max(r.d.degree())
            )));
        }
        let r = r.reduced();
        let degree = r.n.degree().max(r.d.degree());
        if degree > MAX_DEGREE {
            return Err(NetworkError::TooLarge(format!(
                "its impedance has degree {degree}: at most {MAX_DEGREE}"
            )));
        }
        Ok(r)
    }

    /// The same physical network under tension T·f: k̄ = kL/T becomes k̄/f, ξ = c/(2mLω0)
    /// becomes ξ/√f (ω0 ∝ √T), b̄ = b/(mL) stays.
    pub fn at_tension(&self, f: f64) -> Network {
        match self {
            Network::Spring(k) => Network::Spring(k / f),
            Network::Dashpot(xi) => Network::Dashpot(xi / f.sqrt()),
            Network::Inerter(b) => Network::Inerter(*b),
            Network::Series(v) => Network::Series(v.iter().map(|n| n.at_tension(f)).collect()),
            Network::Parallel(v) => Network::Parallel(v.iter().map(|n| n.at_tension(f)).collect()),
        }
    }

    /// Whether any spring is negative (the network may make the cable statically unstable).
    pub fn has_negative(&self) -> bool {
        match self {
            Network::Spring(k) => *k < 0.0,
            Network::Series(v) | Network::Parallel(v) => v.iter().any(Network::has_negative),
            _ => false,
        }
    }

    /// Whether the network has dynamics of its own that make a mode of it (a damper mode): a
    /// pair of poles of its reduced impedance N/D off the origin, as a mass on a spring
    /// gives. Read from the reduced N/D, not from the way the network is written: a TMD with
    /// a dashpot in parallel still has its mass, two inerters in series are one inerter (no
    /// internal node with dynamics), and a dashpot on a support (one real pole, a relaxation)
    /// makes no mode of its own.
    pub fn carries_mass(&self) -> bool {
        if self.check().is_err() {
            return false;
        }
        let r = self.raw_ratio();
        if r.n.is_zero() || r.d.is_zero() {
            return false;
        }
        let r = r.reduced();
        r.d.degree() >= r.d.order_at_zero() + 2
    }

    /// β = u/v, the displacement of the node after the first element of a top-level series
    /// over the cable point's: 1 − X/X_first (for a TMD, the mass over the cable). `None`
    /// for a network without such a node.
    pub fn amplitude_ratio(&self, s: Complex<f64>) -> Option<Complex<f64>> {
        self.amplitude_parts()
            .map(|parts| amplitude_ratio_of(&parts, s))
    }

    /// The whole network's N/D and its first element's, of which β is made
    /// ([`amplitude_ratio_of`]); `None` where [`Network::amplitude_ratio`] is.
    ///
    /// Branches in parallel share both ends, so a parallel network with one branch that
    /// carries mass has that branch's β (a TMD with a dashpot beside it is still a TMD).
    pub fn amplitude_parts(&self) -> Option<(Ratio, Ratio)> {
        match self {
            Network::Series(v) if self.has_moving_node() => {
                Some((self.raw_ratio(), v[0].raw_ratio()))
            }
            Network::Parallel(v) => {
                let mut dynamic = v.iter().filter(|b| b.has_moving_node());
                match (dynamic.next(), dynamic.next()) {
                    (Some(branch), None) => branch.amplitude_parts(),
                    _ => None,
                }
            }
            _ => None,
        }
    }

    /// Whether the network has a node of its own whose motion β describes: it carries mass
    /// ([`Network::carries_mass`]), or it is a TMD however damped. The reduced N/D of a TMD
    /// with a dashpot far above its optimum (η above about 20–45 at μ = 0.02) cancels the
    /// mass's slow relaxation root against the zero beside it (Euclid's tolerance is
    /// relative to the largest coefficient), so carries_mass says no mode of its own, which
    /// is right for the labels; but the mass still moves against the cable by 1 − β, and a
    /// stroke taken as the cable's own motion there was 70 times too large.
    fn has_moving_node(&self) -> bool {
        self.carries_mass() || self.tmd_elements().is_some()
    }

    /// A readable form, for messages and reports.
    pub fn describe(&self) -> String {
        match self {
            Network::Spring(k) => format!("spring({k})"),
            Network::Dashpot(c) => format!("dashpot({c})"),
            Network::Inerter(b) => format!("inerter({b})"),
            Network::Series(v) => format!("series({})", join(v)),
            Network::Parallel(v) => format!("parallel({})", join(v)),
        }
    }

    /// Parses the free form: `spring(K)`, `dashpot(XI)`, `inerter(B)` (nondimensional, as in
    /// the module docs), `series(A, B, …)`, `parallel(A, B, …)`.
    pub fn parse(text: &str) -> Result<Network, String> {
        let mut p = Parser {
            text: text.as_bytes(),
            at: 0,
            depth: 0,
        };
        let net = p.network()?;
        p.space();
        if p.at != p.text.len() {
            return Err(format!("unexpected text at character {}", p.at + 1));
        }
        Ok(net)
    }
}

fn join(v: &[Network]) -> String {
    v.iter()
        .map(Network::describe)
        .collect::<Vec<_>>()
        .join(", ")
}

fn fold(v: &[Network], op: fn(&Ratio, &Ratio) -> Ratio) -> Ratio {
    let mut it = v.iter().map(Network::raw_ratio);
    let first = it.next().expect("checked non-empty");
    it.fold(first, |acc, r| op(&acc, &r))
}

/// β = 1 − X/X_first from [`Network::amplitude_parts`].
pub fn amplitude_ratio_of((whole, first): &(Ratio, Ratio), s: Complex<f64>) -> Complex<f64> {
    Complex::one() - whole.x(s) / first.x(s)
}

struct Parser<'a> {
    text: &'a [u8],
    at: usize,
    depth: usize,
}

impl Parser<'_> {
    fn space(&mut self) {
        while self.at < self.text.len() && self.text[self.at].is_ascii_whitespace() {
            self.at += 1;
        }
    }

    fn expect(&mut self, c: u8) -> Result<(), String> {
        self.space();
        if self.text.get(self.at) == Some(&c) {
            self.at += 1;
            Ok(())
        } else {
            Err(format!(
                "expected '{}' at character {}",
                c as char,
                self.at + 1
            ))
        }
    }

    fn word(&mut self) -> String {
        self.space();
        let start = self.at;
        while self.at < self.text.len()
            && (self.text[self.at].is_ascii_alphanumeric() || self.text[self.at] == b'_')
        {
            self.at += 1;
        }
        String::from_utf8_lossy(&self.text[start..self.at]).into_owned()
    }

    fn number(&mut self) -> Result<f64, String> {
        self.space();
        let start = self.at;
        while self.at < self.text.len()
            && (self.text[self.at].is_ascii_alphanumeric() || b"+-.".contains(&self.text[self.at]))
        {
            self.at += 1;
        }
        let s = String::from_utf8_lossy(&self.text[start..self.at]);
        s.parse::<f64>()
            .map_err(|_| format!("'{s}' at character {} is not a number", start + 1))
    }

    fn network(&mut self) -> Result<Network, String> {
        let at = self.at;
        // Refused while parsing, before the recursion can exhaust the stack.
        self.depth += 1;
        if self.depth > MAX_DEPTH + 1 {
            return Err(format!("groups nested deeper than {MAX_DEPTH}"));
        }
        let name = self.word();
        self.expect(b'(')?;
        let out = match name.as_str() {
            "spring" => Network::Spring(self.number()?),
            "dashpot" => Network::Dashpot(self.number()?),
            "inerter" => Network::Inerter(self.number()?),
            "series" | "parallel" => {
                let mut v = vec![self.network()?];
                loop {
                    self.space();
                    if self.text.get(self.at) == Some(&b',') {
                        self.at += 1;
                        v.push(self.network()?);
                    } else {
                        break;
                    }
                }
                if name == "series" {
                    Network::Series(v)
                } else {
                    Network::Parallel(v)
                }
            }
            other => {
                return Err(format!(
                    "unknown element '{other}' at character {} (spring, dashpot, inerter, series, parallel)",
                    at + 1
                ));
            }
        };
        self.expect(b')')?;
        self.depth -= 1;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_heavily_damped_tmd_keeps_its_amplitude_ratio() {
        // β of the network against the TMD's closed form (docs/model.md §1) from η = 0.08 to
        // 10⁴ times its optimum, where the reduced N/D has cancelled the mass's relaxation.
        let (mu, nu) = (0.02, 0.97);
        for eta in [0.08, 5.0, 45.0, 800.0, 1e4] {
            let net = Network::tmd(mu, nu, eta);
            let device = super::super::device::Device::Tmd {
                mass_ratio: mu,
                freq_ratio: nu,
                damping_ratio: eta,
            };
            for s in [Complex::new(-1e-3, 0.998), Complex::new(-0.01, 2.9)] {
                let (got, want) = (
                    net.amplitude_ratio(s).expect("a TMD has β"),
                    device.amplitude_ratio(s).unwrap(),
                );
                assert!(
                    (got - want).abs() < 1e-9 * want.abs().max(1.0),
                    "η {eta} at {s:?}: {got:?} against {want:?}"
                );
            }
        }
        assert!(
            !Network::tmd(mu, nu, 800.0).carries_mass(),
            "the labels' rule is unchanged"
        );
    }

    #[test]
    fn equivalent_networks_have_the_same_labels() {
        // Labels came from how a network was written: a TMD with dashpot(0.0001) in parallel
        // had its own root numbered cable mode 1 (every cable mode shifted), and two inerters
        // in series got a damper mode that the one inerter they equal does not. A device owns
        // a root only where its reduced N/D has dynamics of its own.
        let tmd = Network::tmd(0.05, 0.9, 0.1);
        let beside = Network::Parallel(vec![tmd.clone(), Network::Dashpot(1e-4)]);
        let pair = Network::Series(vec![Network::Inerter(0.5), Network::Inerter(0.5)]);
        let one = Network::Inerter(0.25);
        assert!(tmd.carries_mass() && beside.carries_mass());
        assert!(!pair.carries_mass() && !one.carries_mass());
        assert!(!Network::viscous(0.5, None, Some(20.0)).carries_mass());
        let spectrum = |n: &Network| {
            let system =
                crate::model::system::System::new(0.0, 0.0, vec![(0.3, n.clone())]).unwrap();
            crate::roots::solve_modes(&system, 3)
        };
        let roots = |sp: &crate::roots::Spectrum| -> Vec<Complex<f64>> {
            (1..=3).map(|k| sp.cable(k).unwrap().s.unwrap()).collect()
        };
        for (a, b, tol, damper) in [(&tmd, &beside, 1e-3, true), (&pair, &one, 1e-9, false)] {
            let (sa, sb) = (spectrum(a), spectrum(b));
            assert!(sa.verified && sb.verified);
            assert_eq!(sa.damper().is_some(), damper, "{}", a.describe());
            assert_eq!(sb.damper().is_some(), damper, "{}", b.describe());
            for (x, y) in roots(&sa).iter().zip(roots(&sb)) {
                assert!((*x - y).abs() < tol, "{}: {x:?} vs {y:?}", b.describe());
            }
        }
    }
    use crate::model::Device;

    type C = Complex<f64>;

    fn points() -> [C; 4] {
        [
            C::new(-0.1, 1.3),
            C::new(-0.02, 0.4),
            C::new(-1.5, 2.2),
            C::new(0.3, 0.0),
        ]
    }

    fn close(a: C, b: C) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn the_tmd_network_is_the_tmd_impedance() {
        let (mu, nu, eta) = (0.03, 0.97, 0.12);
        let r = Network::tmd(mu, nu, eta).ratio().unwrap();
        let d = Device::Tmd {
            mass_ratio: mu,
            freq_ratio: nu,
            damping_ratio: eta,
        };
        for s in points() {
            let z = d.impedance(s);
            assert!(close(r.x(s), z.n / z.d), "{s:?}");
            // β of the network's internal node is the TMD's amplitude ratio.
            let beta = Network::tmd(mu, nu, eta).amplitude_ratio(s).unwrap();
            assert!(close(beta, d.amplitude_ratio(s).unwrap()), "{s:?}");
        }
        assert_eq!(r.d.degree(), 2);
        assert_eq!(r.n.degree(), 2);
    }

    #[test]
    fn named_kinds_have_their_closed_form_impedances() {
        let (xi, ks, kp) = (0.3, 4.0, -0.6);
        for s in points() {
            let ps = C::real(PI) * s;
            // A dashpot: 2πξ.
            let x = Network::viscous(xi, None, None).ratio().unwrap().x(s);
            assert!(close(x, C::real(2.0 * PI * xi)));
            // On a support (docs/model.md §9): N = 2πξ·k̄_s, D = k̄_s + 2π²ξS.
            let x = Network::viscous(xi, None, Some(ks)).ratio().unwrap().x(s);
            let want = C::real(2.0 * PI * xi * ks) / (C::real(ks) + s.scale(2.0 * PI * PI * xi));
            assert!(close(x, want), "{s:?}");
            // A negative-stiffness damper: 2πξ + k̄_p/(πS).
            let x = Network::viscous(xi, Some(kp), None).ratio().unwrap().x(s);
            assert!(close(x, C::real(2.0 * PI * xi) + C::real(kp) / ps), "{s:?}");
            // Both: 1/X = 1/(2πξ + k̄_p/(πS)) + πS/k̄_s.
            let x = Network::viscous(xi, Some(kp), Some(ks))
                .ratio()
                .unwrap()
                .x(s);
            let want = (C::real(2.0 * PI * xi) + C::real(kp) / ps).recip() + ps / C::real(ks);
            assert!(close(x, want.recip()), "{s:?}");
            // A spring: k̄/(πS).
            let x = Network::Spring(ks).ratio().unwrap().x(s);
            assert!(close(x, C::real(ks) / ps));
            // A tuned inerter damper: 1/X = 1/(k̄/(πS) + 2πξ) + 1/(b̄πS).
            let (b, nu, eta) = (0.5, 0.8, 0.3);
            let x = Network::inerter(b, nu, eta).ratio().unwrap().x(s);
            let k = C::real(b * PI * PI * nu * nu) / ps + C::real(2.0 * PI * b * eta * nu);
            let want = (k.recip() + (ps.scale(b)).recip()).recip();
            assert!(close(x, want), "{s:?}");
        }
    }

    #[test]
    fn common_factors_cancel() {
        // Two identical spring-dashpot branches in series: N = (k + cπS)², D = 2πS(k + cπS)
        // before reduction; X = (k + cπS)/(2πS).
        let branch = Network::Parallel(vec![Network::Spring(2.0), Network::Dashpot(0.1)]);
        let net = Network::Series(vec![branch.clone(), branch]);
        let r = net.ratio().unwrap();
        assert_eq!(r.d.degree(), 1, "{r:?}");
        for s in points() {
            let want = (C::real(2.0) + s.scale(2.0 * PI * PI * 0.1)) / s.scale(2.0 * PI);
            assert!(close(r.x(s), want), "{s:?}");
        }
        // Two springs in parallel: (k1 + k2)/(πS), the S shared by N and D gone.
        let r = Network::Parallel(vec![Network::Spring(1.0), Network::Spring(2.0)])
            .ratio()
            .unwrap();
        assert_eq!((r.n.degree(), r.d.degree()), (0, 1));
    }

    #[test]
    fn bad_networks_are_refused() {
        assert_eq!(
            Network::Series(vec![Network::Dashpot(0.0), Network::Spring(1.0)]).ratio(),
            Err(NetworkError::NoPath)
        );
        assert!(matches!(
            Network::Inerter(-1.0).ratio(),
            Err(NetworkError::Negative { .. })
        ));
        assert!(matches!(
            Network::Dashpot(f64::NAN).ratio(),
            Err(NetworkError::NotFinite { .. })
        ));
        assert_eq!(
            Network::Parallel(vec![]).ratio(),
            Err(NetworkError::Empty("parallel"))
        );
        // Size: too many elements, too deep (refused while parsing, whatever the nesting),
        // too high a degree.
        let many = Network::Parallel(vec![Network::Spring(1.0); MAX_ELEMENTS + 1]);
        assert!(matches!(many.ratio(), Err(NetworkError::TooLarge(_))));
        let deep = format!(
            "{}dashpot(1){}",
            "series(".repeat(100_000),
            ")".repeat(100_000)
        );
        assert!(Network::parse(&deep).unwrap_err().contains("deeper"));
        let branch = |k: f64| Network::Parallel(vec![Network::Spring(k), Network::Inerter(0.01)]);
        let chain = Network::Series((1..=5).map(|k| branch(k as f64)).collect());
        assert!(
            matches!(chain.ratio(), Err(NetworkError::TooLarge(_))),
            "{:?}",
            chain.ratio()
        );
        // Five identical branches in series are one branch of a fifth of the stiffness and
        // inertance: degree 2 after the common factor (k + bπ²S²)⁴ is divided out.
        let same = Network::Series(vec![branch(1.0); 5]).ratio().unwrap();
        assert_eq!((same.n.degree(), same.d.degree()), (2, 1), "{same:?}");
        let one = Network::Parallel(vec![Network::Spring(0.2), Network::Inerter(0.002)])
            .ratio()
            .unwrap();
        for s in points() {
            assert!(close(same.x(s), one.x(s)), "{s:?}");
        }
    }

    #[test]
    fn the_free_form_parses_and_prints() {
        let text = "series(parallel(spring(3.5), dashpot(0.02)), inerter(0.01))";
        let net = Network::parse(text).unwrap();
        let want = Network::Series(vec![
            Network::Parallel(vec![Network::Spring(3.5), Network::Dashpot(0.02)]),
            Network::Inerter(0.01),
        ]);
        assert_eq!(net, want);
        assert_eq!(net.describe(), text);
        assert!(net.carries_mass());
        assert!(Network::parse("series(spring(1), foo(2))").is_err());
        assert!(Network::parse("dashpot(1) x").is_err());
        assert!(Network::parse("dashpot(abc)").is_err());
        assert!(!Network::viscous(0.1, Some(1.0), Some(2.0)).carries_mass());
    }
}
