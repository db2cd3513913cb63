//! The one reader of a case's devices: a `[[devices]]` list, or the one-device shorthand
//! `[device]` + `[design]` (a one-entry list whose path in messages is `design`). Each
//! device becomes a [`DeviceTemplate`]: its kind and its nondimensional parameters at the
//! nominal tension, each fixed or free between bounds.
//!
//! Every parameter may be given nondimensionally or as its physical twin (`mass_ratio` or
//! `mass_kg`, `position` or `position_m`, …), not both. A physical value is checked in its
//! own units, converted through the cable (and, for a TMD's spring and dashpot, through the
//! mass and frequency, which must then be fixed) and checked again in nondimensional terms,
//! with a message that names the field the user wrote.

use super::rules::{self, show};
use super::schema::{
    DesignSection, DeviceFields, InerterFields, NetworkFields, SpringFields, TmdFields, VarValue,
    ViscousFields,
};
use super::types::{CaseCable, VarName, VarSpec};
use super::validate::Checker;
use crate::model::limits::{self, Range};
use crate::model::network::Network;
use crate::model::{CableProperties, ClosedKind, DeviceKind};
use serde::Deserialize;

/// One device as the file gives it, before its free parameters are chosen: the kind, its
/// nondimensional parameters at the nominal tension (fixed, or free between bounds) and, for
/// the free form, the network.
#[derive(Clone, Debug, PartialEq)]
pub struct DeviceTemplate {
    /// The kind.
    pub kind: DeviceKind,
    /// Its path in the file (`devices[1]`, or `design` for the one-device form), for
    /// messages.
    pub path: String,
    /// (name, value), `position` first, then the kind's parameters in the order the
    /// reader gives them.
    pub params: Vec<(VarName, VarSpec)>,
    /// The free form's network (kind `network`).
    pub free_form: Option<Network>,
}

impl DeviceTemplate {
    /// The value of parameter `name` in `values` (aligned with [`Self::params`]), if the
    /// device has it.
    pub fn value(&self, values: &[f64], name: VarName) -> Option<f64> {
        self.params
            .iter()
            .position(|(n, _)| *n == name)
            .map(|i| values[i])
    }

    /// Whether parameter `param` is a TMD's mass ratio (what min-mass minimises).
    pub fn is_tmd_mass(&self, param: usize) -> bool {
        self.kind == DeviceKind::Tmd && self.params[param].0 == VarName::MassRatio
    }

    /// The specification of parameter `name`, if the device has it.
    pub fn spec(&self, name: VarName) -> Option<VarSpec> {
        self.params
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }

    /// The position and network for parameter values aligned with [`Self::params`] (at the
    /// nominal tension), under tension factor `f`: the same physical device
    /// ([`Network::at_tension`]).
    pub fn build(&self, values: &[f64], f: f64) -> (f64, Network) {
        let at = |name: VarName| self.value(values, name);
        let need = |name: VarName| at(name).expect("the kind's required parameter");
        let network = match self.kind {
            DeviceKind::Tmd => Network::tmd(
                need(VarName::MassRatio),
                need(VarName::FreqRatio),
                need(VarName::DampingRatio),
            ),
            DeviceKind::Inerter => Network::inerter(
                need(VarName::InertanceRatio),
                need(VarName::FreqRatio),
                need(VarName::DampingRatio),
            ),
            DeviceKind::Viscous => Network::viscous(
                need(VarName::ViscousCoef),
                at(VarName::ParallelStiffness),
                at(VarName::SupportStiffness),
            ),
            DeviceKind::Spring => Network::Spring(need(VarName::Stiffness)),
            DeviceKind::Network => self
                .free_form
                .clone()
                .expect("a network device has its network"),
        };
        (need(VarName::Position), network.at_tension(f))
    }

    /// The parameters' nominal values (fixed values, or the middle of a range).
    pub fn nominal(&self) -> Vec<f64> {
        self.params.iter().map(|(_, v)| v.nominal()).collect()
    }

    /// Whether any parameter is free.
    pub fn has_free(&self) -> bool {
        self.params.iter().any(|(_, v)| v.is_free())
    }

    /// Whether the device can carry a negative stiffness (and so make the system unstable).
    pub fn may_be_negative(&self) -> bool {
        let negative = |(_, v): &(VarName, VarSpec)| match *v {
            VarSpec::Fixed(x) => x < 0.0,
            VarSpec::Free { lo, .. } => lo < 0.0,
        };
        self.params.iter().any(negative)
            || self.free_form.as_ref().is_some_and(Network::has_negative)
    }
}

/// The devices of a case file, each with its path: the `[[devices]]` entries, shape-checked
/// against their kind's declared fields, or the one-device `[device]` + `[design]`; none at
/// all only where `bare` allows a cable without devices.
pub(super) fn device_fields(
    c: &mut Checker,
    devices: Option<&[toml::Value]>,
    one_device: (Option<&str>, Option<&DesignSection>),
    bare: bool,
) -> (Vec<(String, DeviceFields)>, Option<ClosedKind>) {
    let (kind, design) = one_device;
    let shorthand = kind.is_some() || design.is_some();
    match devices {
        Some(_) if shorthand => {
            c.fail(
                "devices",
                "give [[devices]] or the one-device [device] and [design], not both",
            );
            (Vec::new(), None)
        }
        Some(items) => (list_entries(c, items), None),
        None if shorthand => {
            let kind = one_device_kind(c, kind);
            let empty = DesignSection::default();
            let design = design.unwrap_or_else(|| {
                c.missing("design", "the [design] section is missing");
                &empty
            });
            (
                vec![("design".into(), shorthand_fields(c, kind, design))],
                Some(kind),
            )
        }
        None if bare => (Vec::new(), None),
        None => {
            c.missing(
                "devices",
                "no devices: list [[devices]] tables, or give a one-device [device] and [design]",
            );
            (Vec::new(), None)
        }
    }
}

fn one_device_kind(c: &mut Checker, kind: Option<&str>) -> ClosedKind {
    let names = ClosedKind::ALL
        .map(|k| format!("\"{}\"", k.key()))
        .join(" or ");
    match kind.map(|k| (k, ClosedKind::from_key(k))) {
        Some((_, Some(kind))) => kind,
        Some((other, None)) => {
            c.fail(
                "device.kind",
                format!(
                    "`{other}` is not a one-device kind; use {names} (other kinds are listed as [[devices]])"
                ),
            );
            ClosedKind::Tmd
        }
        None => {
            c.missing("device.kind", format!("is missing ({names})"));
            ClosedKind::Tmd
        }
    }
}

/// `[design]` as the fields of the `[device]` kind; a field of the other kind is refused.
fn shorthand_fields(c: &mut Checker, kind: ClosedKind, s: &DesignSection) -> DeviceFields {
    let refuse = |c: &mut Checker, fields: &[(&str, bool)], why: &str| {
        for (key, present) in fields {
            if *present {
                c.fail(&format!("design.{key}"), why);
            }
        }
    };
    match kind {
        ClosedKind::Tmd => {
            refuse(
                c,
                &[("viscous_coef", s.viscous_coef.is_some())],
                "belongs to a viscous damper, not a TMD",
            );
            DeviceFields::Tmd(TmdFields {
                position: s.position.clone(),
                position_m: s.position_m.clone(),
                mass_ratio: s.mass_ratio.clone(),
                mass_kg: s.mass_kg.clone(),
                freq_ratio: s.freq_ratio.clone(),
                stiffness_n_per_m: s.stiffness_n_per_m.clone(),
                damping_ratio: s.damping_ratio.clone(),
                damping_n_s_per_m: s.damping_n_s_per_m.clone(),
            })
        }
        ClosedKind::Viscous => {
            refuse(
                c,
                &[
                    ("mass_ratio", s.mass_ratio.is_some()),
                    ("mass_kg", s.mass_kg.is_some()),
                    ("freq_ratio", s.freq_ratio.is_some()),
                    ("stiffness_n_per_m", s.stiffness_n_per_m.is_some()),
                    ("damping_ratio", s.damping_ratio.is_some()),
                ],
                "belongs to a TMD, not a viscous damper",
            );
            DeviceFields::Viscous(ViscousFields {
                position: s.position.clone(),
                position_m: s.position_m.clone(),
                viscous_coef: s.viscous_coef.clone(),
                damping_n_s_per_m: s.damping_n_s_per_m.clone(),
                ..ViscousFields::default()
            })
        }
    }
}

/// The `[[devices]]` entries, each checked against its kind's declared fields (a wrong
/// field is reported and dropped, so that the rest is still read).
fn list_entries(c: &mut Checker, items: &[toml::Value]) -> Vec<(String, DeviceFields)> {
    if items.is_empty() {
        c.fail("devices", "the list is empty");
    }
    if items.len() > limits::MAX_DEVICES {
        c.fail(
            "devices",
            format!(
                "{} devices: at most {} per cable",
                items.len(),
                limits::MAX_DEVICES
            ),
        );
        return Vec::new();
    }
    let kinds = DeviceFields::KINDS
        .iter()
        .map(|(k, _)| *k)
        .collect::<Vec<_>>()
        .join(", ");
    let mut out = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let path = format!("devices[{i}]");
        let Some(table) = item.as_table() else {
            c.fail(&path, "each [[devices]] entry must be a table");
            continue;
        };
        let kind = match table.get("kind") {
            Some(toml::Value::String(s)) => s.as_str(),
            Some(v) => {
                let message = format!("{} is not a string", super::shown(v));
                c.fail(&format!("{path}.kind"), message);
                continue;
            }
            None => {
                c.fail(&format!("{path}.kind"), format!("is missing ({kinds})"));
                continue;
            }
        };
        let Some(&(kind, fields)) = DeviceFields::KINDS.iter().find(|(k, _)| *k == kind) else {
            c.fail(
                &format!("{path}.kind"),
                format!("\"{kind}\" is not a device kind ({kinds})"),
            );
            continue;
        };
        let mut table = table.clone();
        let unknown = format!("unknown field for a {kind}");
        for p in super::check_fields(&mut table, fields, &path, &unknown, &["kind"]) {
            c.fail(&p.path, p.message);
            c.report(&p.path);
        }
        match DeviceFields::deserialize(toml::Value::Table(table)) {
            Ok(f) => out.push((path, f)),
            Err(e) => c.fail(&path, e.to_string()),
        }
    }
    out
}

/// A number or [lo, hi] as the file gives it, in the reader's terms.
type Given<'a> = Option<&'a VarValue>;

/// One parameter: its nondimensional field and range, its physical twin with its unit and
/// range, and the twin's conversion (or why there is none).
struct Param<'a> {
    name: VarName,
    value: Given<'a>,
    range: &'static Range,
    twin: &'static str,
    twin_value: Given<'a>,
    twin_range: &'static Range,
    unit: &'static str,
}

/// Reads a device's parameters, with the path prefix and whether ranges are allowed.
struct Reader<'a> {
    c: &'a mut Checker,
    path: &'a str,
    ranges: bool,
    cable: Option<&'a CableProperties>,
    /// Whether the cable itself was read (a physical value without it is the cable's
    /// problem, already reported).
    cable_read: bool,
}

const NO_PHYSICAL: &str = "needs a physical [cable] (length_m, mass_per_m, tension_n)";

impl Reader<'_> {
    fn path(&self, key: &str) -> String {
        format!("{}.{key}", self.path)
    }

    /// A finite number, or [lo, hi] with lo ≤ hi (equal bounds fix it) where ranges are
    /// allowed.
    fn raw(&mut self, key: &str, v: &VarValue) -> Option<VarSpec> {
        let path = self.path(key);
        match v {
            VarValue::Fixed(x) if x.is_finite() => Some(VarSpec::Fixed(*x)),
            VarValue::Fixed(x) => {
                self.c
                    .fail(&path, format!("{} is not a finite number", show(*x)));
                None
            }
            VarValue::Range(_) if !self.ranges => {
                self.c.fail(
                    &path,
                    "a range [lo, hi] is for optimising (`run`); a fixed configuration needs a value",
                );
                None
            }
            VarValue::Range(r) if r.len() == 2 && r.iter().all(|x| x.is_finite()) => {
                if r[0] > r[1] {
                    self.c.fail(
                        &path,
                        format!(
                            "[{}, {}]: the lower bound exceeds the upper",
                            show(r[0]),
                            show(r[1])
                        ),
                    );
                    return None;
                }
                if r[0] == r[1] {
                    return Some(VarSpec::Fixed(r[0]));
                }
                Some(VarSpec::Free { lo: r[0], hi: r[1] })
            }
            VarValue::Range(r) => {
                let shown: Vec<String> = r.iter().map(|&x| show(x)).collect();
                self.c.fail(
                    &path,
                    format!(
                        "[{}]: expected a number or [lo, hi] of finite numbers",
                        shown.join(", ")
                    ),
                );
                None
            }
        }
    }

    /// One parameter from its nondimensional field or its physical twin through `convert`
    /// (None: `why_not` says what it lacks). `required`: missing is a problem.
    fn param(
        &mut self,
        p: Param,
        convert: Option<&dyn Fn(f64) -> f64>,
        why_not: &str,
        required: bool,
    ) -> Option<VarSpec> {
        let bounds = |spec: VarSpec| match spec {
            VarSpec::Fixed(v) => vec![v],
            VarSpec::Free { lo, hi } => vec![lo, hi],
        };
        match (p.value, p.twin_value) {
            (Some(_), Some(_)) => {
                let message = format!("give {} or {}, not both", p.name.key(), p.twin);
                self.c.fail(&self.path(p.twin), message);
                None
            }
            (Some(v), None) => {
                let spec = self.raw(p.name.key(), v)?;
                let path = self.path(p.name.key());
                let mut ok = true;
                for x in bounds(spec) {
                    if let Err(e) = rules::in_range(x, p.range) {
                        self.c.fail(&path, e);
                        ok = false;
                    }
                }
                ok.then_some(spec)
            }
            (None, Some(v)) => {
                let spec = self.raw(p.twin, v)?;
                let path = self.path(p.twin);
                let Some(convert) = convert else {
                    if self.cable_read {
                        self.c.fail(&path, why_not);
                    }
                    return None;
                };
                let mut ok = true;
                for x in bounds(spec) {
                    if let Err(e) = rules::in_range(x, p.twin_range) {
                        self.c.fail(&path, e);
                        ok = false;
                        continue;
                    }
                    let value = convert(x);
                    if rules::in_range(value, p.range).is_err() {
                        self.c.fail(
                            &path,
                            format!(
                                "{} {} gives {} = {}, outside {}",
                                show(x),
                                p.unit,
                                p.name.key(),
                                rules::approx(value),
                                rules::describe(p.range)
                            ),
                        );
                        ok = false;
                    }
                }
                ok.then(|| super::validate::map_spec(spec, convert))
            }
            (None, None) => {
                if required {
                    let message = format!("is missing (or give {})", p.twin);
                    self.c.missing(&self.path(p.name.key()), message);
                }
                None
            }
        }
    }

    /// The position, r = x/L.
    fn position(&mut self, r: Given, metres: Given) -> Option<VarSpec> {
        let length = self.cable.map(|p| p.length_m);
        let convert = length.map(|l| move |x: f64| x / l);
        self.param(
            Param {
                name: VarName::Position,
                value: r,
                range: &limits::POSITION,
                twin: "position_m",
                twin_value: metres,
                twin_range: &limits::POSITION_M,
                unit: "m",
            },
            convert.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
            NO_PHYSICAL,
            true,
        )
    }

    /// A stiffness k̄ = kL/T, or k in N/m.
    fn stiffness(
        &mut self,
        (name, value, range): (VarName, Given, &'static Range),
        (twin, twin_value, twin_range): (&'static str, Given, &'static Range),
        required: bool,
    ) -> Option<VarSpec> {
        let scale = self.cable.map(|p| p.length_m / p.tension_n);
        let convert = scale.map(|s| move |k: f64| k * s);
        self.param(
            Param {
                name,
                value,
                range,
                twin,
                twin_value,
                twin_range,
                unit: "N/m",
            },
            convert.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
            NO_PHYSICAL,
            required,
        )
    }

    /// A TMD or a tuned inerter damper: its mass (or inertance) ratio, ν and η. A physical
    /// stiffness or damping converts through the mass (and the frequency): as a range only
    /// when those are fixed.
    fn tuned(
        &mut self,
        (ratio, ratio_value, ratio_twin, twin_value): (VarName, Given, &'static str, Given),
        (nu, k): (Given, Given),
        (eta, cd): (Given, Given),
    ) -> Option<Vec<(VarName, VarSpec)>> {
        let p = self.cable.copied();
        let to_mu = p.map(|p| move |m: f64| m / p.cable_mass_kg());
        let range = if ratio == VarName::MassRatio {
            &limits::MASS_RATIO
        } else {
            &limits::INERTANCE_RATIO
        };
        let mu = self.param(
            Param {
                name: ratio,
                value: ratio_value,
                range,
                twin: ratio_twin,
                twin_value,
                twin_range: &limits::MASS_KG,
                unit: "kg",
            },
            to_mu.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
            NO_PHYSICAL,
            true,
        );
        // K → ν needs the mass fixed; C → η needs mass and frequency fixed.
        let fixed_mass = match (mu, p) {
            (Some(VarSpec::Fixed(m)), Some(p)) => Some(m * p.cable_mass_kg()),
            _ => None,
        };
        let omega0 = p.map(|p| p.omega0_rad_s());
        let to_nu = fixed_mass
            .zip(omega0)
            .map(|(m, w0)| move |k: f64| (k / m).sqrt() / w0);
        let why = |needs: &'static str| if p.is_none() { NO_PHYSICAL } else { needs };
        let nu = self.param(
            Param {
                name: VarName::FreqRatio,
                value: nu,
                range: &limits::FREQ_RATIO,
                twin: "stiffness_n_per_m",
                twin_value: k,
                twin_range: &limits::STIFFNESS_N_PER_M,
                unit: "N/m",
            },
            to_nu.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
            why(
                "needs a fixed mass (mass_ratio or mass_kg) to give ν; give freq_ratio as a range instead",
            ),
            true,
        );
        let fixed_omega_d = match (nu, omega0) {
            (Some(VarSpec::Fixed(n)), Some(w0)) => Some(n * w0),
            _ => None,
        };
        let to_eta = fixed_mass
            .zip(fixed_omega_d)
            .map(|(m, wd)| move |cd: f64| cd / (2.0 * m * wd));
        let eta = self.param(
            Param {
                name: VarName::DampingRatio,
                value: eta,
                range: &limits::DAMPING_RATIO,
                twin: "damping_n_s_per_m",
                twin_value: cd,
                twin_range: &limits::DAMPING_N_S_PER_M,
                unit: "N·s/m",
            },
            to_eta.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
            why(
                "needs a fixed mass and a fixed frequency (or spring rate) to give η; give damping_ratio as a range instead",
            ),
            true,
        );
        Some(vec![
            (ratio, mu?),
            (VarName::FreqRatio, nu?),
            (VarName::DampingRatio, eta?),
        ])
    }

    fn viscous(&mut self, f: &ViscousFields) -> Option<Vec<(VarName, VarSpec)>> {
        let p = self.cable.copied();
        let to_xi = p.map(|p| move |cv: f64| crate::model::viscous_coef_from_physical(&p, cv));
        let xi = self.param(
            Param {
                name: VarName::ViscousCoef,
                value: f.viscous_coef.as_ref(),
                range: &limits::VISCOUS_COEF,
                twin: "damping_n_s_per_m",
                twin_value: f.damping_n_s_per_m.as_ref(),
                twin_range: &limits::DAMPING_N_S_PER_M,
                unit: "N·s/m",
            },
            to_xi.as_ref().map(|f| f as &dyn Fn(f64) -> f64),
            NO_PHYSICAL,
            true,
        );
        let given = |v: &Option<VarValue>, w: &Option<VarValue>| v.is_some() || w.is_some();
        let support = self.stiffness(
            (
                VarName::SupportStiffness,
                f.support_stiffness.as_ref(),
                &limits::POSITIVE_STIFFNESS,
            ),
            (
                "support_stiffness_n_per_m",
                f.support_stiffness_n_per_m.as_ref(),
                &limits::POSITIVE_N_PER_M,
            ),
            false,
        );
        let parallel = self.stiffness(
            (
                VarName::ParallelStiffness,
                f.parallel_stiffness.as_ref(),
                &limits::SIGNED_STIFFNESS,
            ),
            (
                "parallel_stiffness_n_per_m",
                f.parallel_stiffness_n_per_m.as_ref(),
                &limits::SIGNED_N_PER_M,
            ),
            false,
        );
        let mut params = vec![(VarName::ViscousCoef, xi?)];
        if given(&f.support_stiffness, &f.support_stiffness_n_per_m) {
            params.push((VarName::SupportStiffness, support?));
        }
        if given(&f.parallel_stiffness, &f.parallel_stiffness_n_per_m) {
            params.push((VarName::ParallelStiffness, parallel?));
        }
        Some(params)
    }

    fn network(&mut self, f: &NetworkFields) -> Option<Network> {
        match f.network.as_deref() {
            Some(s) => match Network::parse(s) {
                Ok(n) => Some(n),
                Err(e) => {
                    self.c.fail(&self.path("network"), e);
                    None
                }
            },
            None => {
                self.c.missing(
                    &self.path("network"),
                    "is missing, e.g. \"series(dashpot(0.5), spring(40))\"",
                );
                None
            }
        }
    }
}

/// The template of one device's fields at `path`; with `ranges`, a parameter may be free.
/// `cable` is None where the cable could not be read (its problem is reported).
pub(super) fn template(
    c: &mut Checker,
    (path, fields): &(String, DeviceFields),
    cable: Option<&CaseCable>,
    ranges: bool,
) -> Option<DeviceTemplate> {
    let physical = cable.and_then(CaseCable::physical);
    let mut r = Reader {
        c: &mut *c,
        path,
        ranges,
        cable: physical,
        cable_read: cable.is_some(),
    };
    let (kind, position, params, free_form) = match fields {
        DeviceFields::Tmd(f) => (
            DeviceKind::Tmd,
            r.position(f.position.as_ref(), f.position_m.as_ref()),
            r.tuned(
                (
                    VarName::MassRatio,
                    f.mass_ratio.as_ref(),
                    "mass_kg",
                    f.mass_kg.as_ref(),
                ),
                (f.freq_ratio.as_ref(), f.stiffness_n_per_m.as_ref()),
                (f.damping_ratio.as_ref(), f.damping_n_s_per_m.as_ref()),
            ),
            None,
        ),
        DeviceFields::Inerter(InerterFields {
            position,
            position_m,
            inertance_ratio,
            inertance_kg,
            freq_ratio,
            stiffness_n_per_m,
            damping_ratio,
            damping_n_s_per_m,
        }) => (
            DeviceKind::Inerter,
            r.position(position.as_ref(), position_m.as_ref()),
            r.tuned(
                (
                    VarName::InertanceRatio,
                    inertance_ratio.as_ref(),
                    "inertance_kg",
                    inertance_kg.as_ref(),
                ),
                (freq_ratio.as_ref(), stiffness_n_per_m.as_ref()),
                (damping_ratio.as_ref(), damping_n_s_per_m.as_ref()),
            ),
            None,
        ),
        DeviceFields::Viscous(f) => (
            DeviceKind::Viscous,
            r.position(f.position.as_ref(), f.position_m.as_ref()),
            r.viscous(f),
            None,
        ),
        DeviceFields::Spring(SpringFields {
            position,
            position_m,
            stiffness,
            stiffness_n_per_m,
        }) => (
            DeviceKind::Spring,
            r.position(position.as_ref(), position_m.as_ref()),
            r.stiffness(
                (
                    VarName::Stiffness,
                    stiffness.as_ref(),
                    &limits::SIGNED_STIFFNESS,
                ),
                (
                    "stiffness_n_per_m",
                    stiffness_n_per_m.as_ref(),
                    &limits::SIGNED_N_PER_M,
                ),
                true,
            )
            .map(|k| vec![(VarName::Stiffness, k)]),
            None,
        ),
        DeviceFields::Network(f) => {
            let position = r.position(f.position.as_ref(), f.position_m.as_ref());
            let network = r.network(f);
            let params = network.as_ref().map(|_| Vec::new());
            (DeviceKind::Network, position, params, network)
        }
    };
    let mut all = vec![(VarName::Position, position?)];
    all.extend(params?);
    let template = DeviceTemplate {
        kind,
        path: path.clone(),
        params: all,
        free_form,
    };
    // A fixed network is checked now, so that its problem names this device.
    if !template.has_free() {
        let (_, network) = template.build(&template.nominal(), 1.0);
        if let Err(e) = network.check().and_then(|()| network.ratio().map(|_| ())) {
            c.fail(path, e.to_string());
            return None;
        }
    }
    Some(template)
}
