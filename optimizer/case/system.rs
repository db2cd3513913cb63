//! A fixed configuration of several devices on one cable, for `modes --system` and
//! `frf --system`: the case file's `[cable]` and its `[[devices]]` tables (or a one-device
//! case's `[device]` and `[design]` with fixed values), checked into a [`Layout`].
//!
//! ```toml
//! [cable]                         # as in a case file; intrinsic_damping_ratio optional
//! length_m = 93.0
//! ...
//! intrinsic_damping_ratio = 0.001 # the bare cable's mode-1 ζ (mass-proportional)
//!
//! [[devices]]
//! kind = "tmd"                    # tmd | viscous | inerter | spring | network
//! position = 0.45                 # or position_m
//! mass_ratio = 0.01               # or mass_kg
//! freq_ratio = 0.98               # or stiffness_n_per_m
//! damping_ratio = 0.08            # or damping_n_s_per_m
//!
//! [[devices]]
//! kind = "viscous"
//! position_m = 1.86
//! damping_n_s_per_m = 2.0e5       # or viscous_coef
//! support_stiffness_n_per_m = 5e7 # optional, or support_stiffness = k·L/T
//! parallel_stiffness = -0.5       # optional (negative: a negative-stiffness damper)
//! ```
//!
//! `inerter` (a tuned inerter damper, grounded) takes `inertance_ratio` = b/(mL) or
//! `inertance_kg`, with `freq_ratio`/`stiffness_n_per_m` (ω = √(k/b)) and
//! `damping_ratio`/`damping_n_s_per_m` (η = c/(2bω)); `spring` takes `stiffness` = k·L/T or
//! `stiffness_n_per_m`; `network` takes `network = "series(parallel(spring(K), dashpot(XI)),
//! inerter(B))"` in the nondimensional elements of [`crate::model::network`]. A case file's
//! optimisation sections (`[objective]`, `[robust]`, …) are allowed and not used.
//!
//! Over 1 000 lines with its tests: every device kind's fields, their alternatives (ratios or
//! physical values) and their ranges are read here by hand from the TOML table. It is to
//! become one serde schema with the one-device reader (issue 28).

use super::schema::DeviceFields;
use super::types::CaseBending;
use super::types::{CaseCable, CaseError, Problem, VarSpec};
use super::validate::{Checker, cable_and_bending, map_spec};
use crate::model::Ends;
use crate::model::bare_modes;
use crate::model::layout::{Layout, LayoutError, MAX_DEVICES};
use crate::model::limits::{self, Range};
use crate::model::limits::{
    DAMPING_N_S_PER_M, INERTANCE_RATIO, MASS_KG, POSITIVE_N_PER_M, POSITIVE_STIFFNESS,
    SIGNED_N_PER_M, SIGNED_STIFFNESS,
};
use crate::model::network::Network;
use std::collections::BTreeSet;

/// One device as the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct DeviceEntry {
    /// The kind's name (`tmd`, `viscous`, …).
    pub kind: &'static str,
    /// r = x/L.
    pub position: f64,
    /// The device's network, nondimensional.
    pub network: Network,
}

/// One device as the file gives it, before its free parameters are chosen: the kind, its
/// nondimensional parameters at the nominal tension (fixed, or free between bounds) and, for
/// the free form, the network.
#[derive(Clone, Debug, PartialEq)]
pub struct DeviceTemplate {
    /// The kind's name.
    pub kind: &'static str,
    /// Its path in the file (`devices[1]`), for messages.
    pub path: String,
    /// (name, value), `position` first, then the kind's parameters in the order the
    /// reader gives them.
    pub params: Vec<(&'static str, VarSpec)>,
    /// The free form's network (kind `network`).
    pub free_form: Option<Network>,
}

impl DeviceTemplate {
    /// The value of parameter `name` in `values` (aligned with [`Self::params`]), if the
    /// device has it.
    pub fn value(&self, values: &[f64], name: &str) -> Option<f64> {
        self.params
            .iter()
            .position(|(n, _)| *n == name)
            .map(|i| values[i])
    }

    /// Whether parameter `param` is a TMD's mass ratio (what min-mass minimises).
    pub fn is_tmd_mass(&self, param: usize) -> bool {
        self.kind == "tmd" && self.params[param].0 == "mass_ratio"
    }

    /// The position and network for parameter values aligned with [`Self::params`] (at the
    /// nominal tension), under tension factor `f`: the same physical device
    /// ([`Network::at_tension`]).
    pub fn build(&self, values: &[f64], f: f64) -> (f64, Network) {
        let at = |name: &str| self.value(values, name);
        let need = |name: &str| at(name).expect("the kind's required parameter");
        let network = match self.kind {
            "tmd" => Network::tmd(
                need("mass_ratio"),
                need("freq_ratio"),
                need("damping_ratio"),
            ),
            "inerter" => Network::inerter(
                need("inertance_ratio"),
                need("freq_ratio"),
                need("damping_ratio"),
            ),
            "viscous" => Network::viscous(
                need("viscous_coef"),
                at("parallel_stiffness"),
                at("support_stiffness"),
            ),
            "spring" => Network::Spring(need("stiffness")),
            _ => self
                .free_form
                .clone()
                .expect("a network device has its network"),
        };
        (need("position"), network.at_tension(f))
    }

    /// The parameters' nominal values (fixed values, or the middle of a range).
    pub fn nominal(&self) -> Vec<f64> {
        self.params.iter().map(|(_, v)| v.nominal()).collect()
    }

    /// Whether any parameter is free.
    pub fn has_free(&self) -> bool {
        self.params.iter().any(|(_, v)| v.is_free())
    }

    /// Whether the device can carry a negative stiffness (and so make the layout unstable).
    pub fn may_be_negative(&self) -> bool {
        let negative = |(_, v): &(&str, VarSpec)| match *v {
            VarSpec::Fixed(x) => x < 0.0,
            VarSpec::Free { lo, .. } => lo < 0.0,
        };
        self.params.iter().any(negative)
            || self.free_form.as_ref().is_some_and(Network::has_negative)
    }
}

/// A checked configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemCase {
    /// A short name for reports.
    pub name: String,
    /// The cable.
    pub cable: CaseCable,
    /// The bare cable's mode-1 ζ from intrinsic (mass-proportional) damping.
    pub intrinsic_damping_ratio: f64,
    /// The devices, in file order.
    pub devices: Vec<DeviceEntry>,
    /// The characteristic function's layout (c̄ from the intrinsic ratio).
    pub layout: Layout,
}

/// Sections of a case file that do not affect a fixed configuration.
const IGNORED: &[&str] = &[
    "objective",
    "robust",
    "requirement",
    "sweep",
    "solver",
    "spec",
    "mr",
    "environment",
];

/// What every reader of `[[devices]]` takes from a file: its table, name, cable, intrinsic
/// damping and device templates.
pub(super) struct DeviceFile {
    /// The whole file.
    pub table: toml::Table,
    /// The name (the file's stem without `name`).
    pub name: String,
    /// The cable.
    pub cable: CaseCable,
    /// The bare cable's mode-1 ζ.
    pub intrinsic: f64,
    /// The cable's bending stiffness (checked at the nominal tension).
    pub bending: Option<CaseBending>,
    /// The devices, in file order.
    pub templates: Vec<DeviceTemplate>,
}

/// Reads the cable and the devices. With `ranges`, a parameter may be free (`[lo, hi]`);
/// without, every value must be fixed.
pub(super) fn read_devices(
    text: &str,
    source: &str,
    ranges: bool,
) -> Result<DeviceFile, CaseError> {
    let fail = |problems: Vec<Problem>| CaseError {
        file: source.into(),
        problems,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let table: toml::Table = toml::from_str(text).map_err(|e| {
        fail(vec![Problem {
            path: "file".into(),
            message: super::syntax_error(text, &e),
        }])
    })?;
    let reported = BTreeSet::new();
    let mut c = Checker::new(&reported);
    for key in table.keys() {
        let known = matches!(
            key.as_str(),
            "name" | "description" | "cable" | "devices" | "device" | "design"
        ) || IGNORED.contains(&key.as_str());
        if matches!(key.as_str(), "cables" | "cables_csv") {
            c.fail(
                key,
                "a whole-bridge batch is for `run`; a fixed configuration (`modes --system`, `frf --system`) is one cable",
            );
        } else if !known {
            c.fail(
                key,
                "unknown section or field (known: name, description, cable, devices, device, design, and a case's optimisation sections)",
            );
        }
    }
    let name = match table.get("name") {
        Some(toml::Value::String(s)) => super::rules::printable(s),
        Some(v) => {
            c.fail("name", format!("{} is not a string", super::shown(v)));
            String::new()
        }
        None => std::path::Path::new(source)
            .file_stem()
            .map_or("system".into(), |s| {
                super::rules::printable(&s.to_string_lossy())
            }),
    };
    let (cable, intrinsic, bending) = cable_and_intrinsic(&mut c, table.get("cable"));
    let entries = device_tables(&mut c, &table);
    let mut templates = Vec::new();
    for (path, t) in &entries {
        if let Some(d) = device(&mut c, path, t, cable.as_ref(), ranges) {
            templates.push(d);
        }
    }
    let problems = c.into_problems();
    if !problems.is_empty() {
        return Err(fail(problems));
    }
    Ok(DeviceFile {
        table,
        name,
        cable: cable.expect("no problems: the cable was read"),
        intrinsic,
        bending,
        templates,
    })
}

/// c̄ = 2ζ1ω1 of the bare cable with mode-1 ratio `intrinsic` (the root S² + c̄S + ω1² = 0 has
/// ζ = c̄/(2ω1)).
pub fn intrinsic_coefficient(model: &crate::model::CableModel<f64>, intrinsic: f64) -> f64 {
    if intrinsic == 0.0 {
        return 0.0;
    }
    2.0 * intrinsic * bare_modes(model, 1)[0].freq
}

/// The cable of one tension scenario as the characteristic function takes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioCable {
    /// The tension over the nominal.
    pub factor: f64,
    /// Irvine's λ² of the model (0 with bending: the beam is modelled taut).
    pub lambda2: f64,
    /// c̄ = c/(mω0) of intrinsic damping.
    pub intrinsic: f64,
    /// ξ = L√(T/EI) at this tension and the ends, if bending is modelled.
    pub bending: Option<(f64, Ends)>,
}

impl ScenarioCable {
    /// The scenario at tension factor `f` of `cable` with mode-1 intrinsic ratio `intrinsic`
    /// (c̄ scales as 1/√f: the damping coefficient stays, ω0 ∝ √T) and `bending`.
    pub fn at(cable: &CaseCable, intrinsic: f64, bending: Option<&CaseBending>, f: f64) -> Self {
        let undamped = |g: f64| ScenarioCable {
            factor: g,
            lambda2: if bending.is_some() {
                0.0
            } else {
                cable.lambda2_at(g)
            },
            intrinsic: 0.0,
            bending: bending.map(|b| (b.xi_at(cable, g), b.ends)),
        };
        // c̄ from the bare cable's mode 1 at the nominal tension (the beam's, with bending).
        let c_bar = intrinsic_coefficient(&undamped(1.0).model(), intrinsic);
        ScenarioCable {
            intrinsic: c_bar / f.sqrt(),
            ..undamped(f)
        }
    }

    /// The bare cable's model.
    pub fn model(&self) -> crate::model::CableModel<f64> {
        crate::model::CableModel::with_bending(self.lambda2, self.bending)
            .expect("a bending scenario is taut (λ² = 0)")
    }
}

/// The layout of `templates` with parameter values `values` (one list per device) on the
/// scenario's cable; a problem names the field at fault.
pub fn layout_of(
    templates: &[DeviceTemplate],
    values: &[Vec<f64>],
    sc: &ScenarioCable,
    check_stable: bool,
) -> Result<Layout, Problem> {
    let path_of = |index: usize| templates[index].path.clone();
    Layout::new(
        sc.lambda2,
        sc.intrinsic,
        templates
            .iter()
            .zip(values)
            .map(|(t, v)| t.build(v, sc.factor))
            .collect(),
    )
    .and_then(|l| match sc.bending {
        Some((xi, ends)) => l.with_bending(xi, ends),
        None => Ok(l),
    })
    .and_then(|l| {
        if check_stable {
            l.check_stable()?;
        }
        Ok(l)
    })
    .map_err(|e| {
        let (path, message) = match &e {
            LayoutError::Network { index, source } => (path_of(*index), source.to_string()),
            LayoutError::Position { index, .. } => {
                (format!("{}.position", path_of(*index)), e.to_string())
            }
            LayoutError::Overlap { second, .. } => {
                (format!("{}.position", path_of(*second)), e.to_string())
            }
            LayoutError::TooMany(_) => ("devices".into(), e.to_string()),
            LayoutError::Cable { .. } => ("cable".into(), e.to_string()),
            LayoutError::Bending { .. } => ("cable".into(), e.to_string()),
            LayoutError::Unstable { .. } => ("devices".into(), e.to_string()),
        };
        Problem { path, message }
    })
}

/// Parses and checks a configuration's text. `source` names it in messages.
pub fn parse_system(text: &str, source: &str) -> Result<SystemCase, CaseError> {
    let file = read_devices(text, source, false)?;
    let values: Vec<Vec<f64>> = file.templates.iter().map(DeviceTemplate::nominal).collect();
    system_of(
        file.name,
        (&file.cable, file.intrinsic, file.bending.as_ref()),
        &file.templates,
        &values,
        source,
    )
}

/// The configuration of `templates` at parameter `values` (per device, aligned with its
/// params) on a cable with its intrinsic damping ratio and bending, at the nominal tension:
/// a fixed file's, or a result's design read back.
pub fn system_of(
    name: String,
    (cable, intrinsic, bending): (&CaseCable, f64, Option<&CaseBending>),
    templates: &[DeviceTemplate],
    values: &[Vec<f64>],
    source: &str,
) -> Result<SystemCase, CaseError> {
    let nominal = ScenarioCable::at(cable, intrinsic, bending, 1.0);
    let layout = layout_of(templates, values, &nominal, true).map_err(|p| CaseError {
        file: source.into(),
        problems: vec![p],
    })?;
    let devices = templates
        .iter()
        .zip(values)
        .map(|(t, v)| {
            let (position, network) = t.build(v, 1.0);
            DeviceEntry {
                kind: t.kind,
                position,
                network,
            }
        })
        .collect();
    Ok(SystemCase {
        name,
        cable: *cable,
        intrinsic_damping_ratio: intrinsic,
        devices,
        layout,
    })
}

/// Reads and checks a configuration file.
pub fn load_system(path: &std::path::Path) -> Result<SystemCase, CaseError> {
    let (text, source) = super::read_case_file(path)?;
    parse_system(&text, &source)
}

/// The cable, its intrinsic damping ratio and its bending stiffness.
fn cable_and_intrinsic(
    c: &mut Checker,
    v: Option<&toml::Value>,
) -> (Option<CaseCable>, f64, Option<CaseBending>) {
    let Some(v) = v else {
        c.fail("cable", "the [cable] section is missing");
        return (None, 0.0, None);
    };
    let Some(t) = v.as_table() else {
        c.fail("cable", "[cable] must be a table");
        return (None, 0.0, None);
    };
    let mut t = t.clone();
    let intrinsic = match t.remove("intrinsic_damping_ratio") {
        None => 0.0,
        Some(v) => match number(&v) {
            Some(x) => c
                .number(
                    "cable.intrinsic_damping_ratio",
                    Some(x),
                    &limits::INTRINSIC_DAMPING_RATIO,
                )
                .unwrap_or(0.0),
            None => {
                c.fail(
                    "cable.intrinsic_damping_ratio",
                    format!("{} is not a number", super::shown(&v)),
                );
                0.0
            }
        },
    };
    let (cable, bending) = cable_and_bending(c, &t);
    (cable, intrinsic, bending)
}

/// The device tables with their paths: `[[devices]]`, or `[device]` + `[design]`.
fn device_tables(c: &mut Checker, table: &toml::Table) -> Vec<(String, toml::Table)> {
    let single = table.contains_key("device") || table.contains_key("design");
    match table.get("devices") {
        Some(_) if single => {
            c.fail(
                "devices",
                "give [[devices]] or the one-device [device] and [design], not both",
            );
            Vec::new()
        }
        Some(toml::Value::Array(items)) => {
            if items.is_empty() {
                c.fail("devices", "the list is empty");
            }
            if items.len() > MAX_DEVICES {
                c.fail(
                    "devices",
                    format!("{} devices: at most {MAX_DEVICES} per cable", items.len()),
                );
                return Vec::new();
            }
            let mut out = Vec::new();
            for (i, item) in items.iter().enumerate() {
                let path = format!("devices[{i}]");
                match item.as_table() {
                    Some(t) => out.push((path, t.clone())),
                    None => c.fail(&path, "each [[devices]] entry must be a table"),
                }
            }
            out
        }
        Some(_) => {
            c.fail("devices", "write each device as a [[devices]] table");
            Vec::new()
        }
        None if single => {
            let mut t = table
                .get("design")
                .and_then(|v| v.as_table())
                .cloned()
                .unwrap_or_default();
            let kind = table
                .get("device")
                .and_then(|v| v.as_table())
                .and_then(|d| d.get("kind"))
                .cloned()
                .unwrap_or_else(|| toml::Value::String("tmd".into()));
            t.insert("kind".into(), kind);
            vec![("design".into(), t)]
        }
        None => {
            c.fail("devices", "no devices: add [[devices]] tables");
            Vec::new()
        }
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The fields of one device table, each read once.
struct Fields<'a> {
    path: &'a str,
    table: &'a toml::Table,
    /// Whether `[lo, hi]` ranges (free parameters) are allowed.
    ranges: bool,
}

/// A value read from a field: fixed or free, and whether it was the physical twin.
type Read = Option<(VarSpec, bool)>;

impl Fields<'_> {
    fn path(&self, key: &str) -> String {
        format!("{}.{key}", self.path)
    }

    /// A number, or `[lo, hi]` where ranges are allowed, each value in range, if given.
    fn spec(&self, c: &mut Checker, key: &str, range: &Range) -> Option<VarSpec> {
        let v = self.table.get(key)?;
        let path = self.path(key);
        match v {
            toml::Value::Array(_) if !self.ranges => {
                c.fail(
                    &path,
                    "a range [lo, hi] is for optimising (`run`); a fixed configuration needs a value",
                );
                None
            }
            toml::Value::Array(items) => {
                let bounds: Option<Vec<f64>> = items.iter().map(number).collect();
                match bounds.as_deref() {
                    Some(&[lo, hi]) if lo < hi => {
                        let lo = c.number(&path, Some(lo), range);
                        let hi = c.number(&path, Some(hi), range);
                        Some(VarSpec::Free { lo: lo?, hi: hi? })
                    }
                    Some(&[lo, hi]) if lo == hi => {
                        c.number(&path, Some(lo), range).map(VarSpec::Fixed)
                    }
                    _ => {
                        c.fail(
                            &path,
                            format!(
                                "{}: expected a number or [lo, hi] with lo < hi",
                                super::shown(v)
                            ),
                        );
                        None
                    }
                }
            }
            _ => match number(v) {
                Some(x) => c.number(&path, Some(x), range).map(VarSpec::Fixed),
                None => {
                    c.fail(&path, format!("{} is not a number", super::shown(v)));
                    None
                }
            },
        }
    }

    /// One of a nondimensional field and its physical twin: (value, given physically).
    fn either(
        &self,
        c: &mut Checker,
        (nd, nd_range): (&str, &Range),
        (phys, phys_range): (&str, &Range),
        required: bool,
    ) -> Read {
        let a = self.spec(c, nd, nd_range);
        let b = self.spec(c, phys, phys_range);
        match (self.table.contains_key(nd), self.table.contains_key(phys)) {
            (true, true) => {
                c.fail(&self.path(phys), format!("give {nd} or {phys}, not both"));
                None
            }
            (true, false) => a.map(|x| (x, false)),
            (false, true) => b.map(|x| (x, true)),
            (false, false) => {
                if required {
                    c.fail(&self.path(nd), format!("is missing (or give {phys})"));
                }
                None
            }
        }
    }
}

/// The fixed value of a spec, if it is fixed.
fn fixed(spec: VarSpec) -> Option<f64> {
    match spec {
        VarSpec::Fixed(v) => Some(v),
        VarSpec::Free { .. } => None,
    }
}

/// Physical data for converting physical fields, or the reason there is none.
fn physical<'a>(
    c: &mut Checker,
    path: &str,
    cable: Option<&'a CaseCable>,
) -> Option<&'a crate::model::CableProperties> {
    match cable {
        Some(CaseCable::Physical(p)) => Some(p),
        Some(CaseCable::Nondimensional { .. }) => {
            c.fail(
                path,
                "a physical value needs a physical [cable] (length_m, mass_per_m, tension_n, …)",
            );
            None
        }
        None => None, // the cable's own problem is reported
    }
}

fn device(
    c: &mut Checker,
    path: &str,
    t: &toml::Table,
    cable: Option<&CaseCable>,
    ranges: bool,
) -> Option<DeviceTemplate> {
    let kind = match t.get("kind") {
        Some(toml::Value::String(s)) => s.as_str(),
        Some(v) => {
            c.fail(
                &format!("{path}.kind"),
                format!("{} is not a string", super::shown(v)),
            );
            return None;
        }
        None => {
            c.fail(
                &format!("{path}.kind"),
                "is missing (tmd, viscous, inerter, spring, network)",
            );
            return None;
        }
    };
    let Some(&(kind, fields)) = DeviceFields::KINDS.iter().find(|(k, _)| *k == kind) else {
        c.fail(
            &format!("{path}.kind"),
            format!("\"{kind}\" is not a device kind (tmd, viscous, inerter, spring, network)"),
        );
        return None;
    };
    for key in t.keys() {
        let ok = key == "kind" || fields.iter().any(|(f, _)| f == key);
        if !ok {
            let names: Vec<&str> = fields.iter().map(|(f, _)| *f).collect();
            c.fail(
                &format!("{path}.{key}"),
                format!("unknown field for a {kind} (known: {})", names.join(", ")),
            );
        }
    }
    let f = Fields {
        path,
        table: t,
        ranges,
    };
    let position = match f.either(
        c,
        ("position", &limits::POSITION),
        ("position_m", &limits::POSITION_M),
        true,
    ) {
        Some((r, false)) => Some(r),
        Some((x, true)) => physical(c, &f.path("position_m"), cable).and_then(|p| {
            let r = map_spec(x, |x| x / p.length_m);
            let ends = match r {
                VarSpec::Fixed(v) => vec![v],
                VarSpec::Free { lo, hi } => vec![lo, hi],
            };
            let mut ok = true;
            for v in ends {
                if let Err(e) = crate::case::rules::position(v) {
                    c.fail(
                        &f.path("position_m"),
                        format!("{} m is x/L = {e}", v * p.length_m),
                    );
                    ok = false;
                }
            }
            ok.then_some(r)
        }),
        None => None,
    };
    let mut free_form = None;
    let params: Option<Vec<(&'static str, VarSpec)>> = match kind {
        "tmd" | "inerter" => tuned(c, &f, kind, cable),
        "viscous" => viscous(c, &f, cable),
        "spring" => f
            .either(
                c,
                ("stiffness", &SIGNED_STIFFNESS),
                ("stiffness_n_per_m", &SIGNED_N_PER_M),
                true,
            )
            .and_then(|(k, phys)| stiffness(c, &f.path("stiffness_n_per_m"), k, phys, cable))
            .map(|k| vec![("stiffness", k)]),
        _ => match t.get("network") {
            Some(toml::Value::String(s)) => match Network::parse(s) {
                Ok(n) => {
                    free_form = Some(n);
                    Some(Vec::new())
                }
                Err(e) => {
                    c.fail(&f.path("network"), e);
                    None
                }
            },
            Some(v) => {
                c.fail(
                    &f.path("network"),
                    format!("{} is not a string", super::shown(v)),
                );
                None
            }
            None => {
                c.fail(
                    &f.path("network"),
                    "is missing, e.g. \"series(dashpot(0.5), spring(40))\"",
                );
                None
            }
        },
    };
    let mut all = vec![("position", position?)];
    all.extend(params?);
    let template = DeviceTemplate {
        kind,
        path: path.to_string(),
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

/// k̄ = kL/T of a stiffness given either way.
fn stiffness(
    c: &mut Checker,
    path: &str,
    k: VarSpec,
    phys: bool,
    cable: Option<&CaseCable>,
) -> Option<VarSpec> {
    if !phys {
        return Some(k);
    }
    physical(c, path, cable).map(|p| map_spec(k, |k| k * p.length_m / p.tension_n))
}

/// A TMD or a tuned inerter damper: series(parallel(k, c), mass or inertance). A physical
/// stiffness or damping converts through the mass (and the stiffness): as a range only when
/// those are fixed.
fn tuned(
    c: &mut Checker,
    f: &Fields,
    kind: &'static str,
    cable: Option<&CaseCable>,
) -> Option<Vec<(&'static str, VarSpec)>> {
    let (ratio, ratio_phys) = if kind == "tmd" {
        (("mass_ratio", &limits::MASS_RATIO), ("mass_kg", &MASS_KG))
    } else {
        (
            ("inertance_ratio", &INERTANCE_RATIO),
            ("inertance_kg", &MASS_KG),
        )
    };
    let mu = f.either(c, ratio, ratio_phys, true);
    let nu = f.either(
        c,
        ("freq_ratio", &limits::FREQ_RATIO),
        ("stiffness_n_per_m", &POSITIVE_N_PER_M),
        true,
    );
    let eta = f.either(
        c,
        ("damping_ratio", &limits::DAMPING_RATIO),
        ("damping_n_s_per_m", &DAMPING_N_S_PER_M),
        true,
    );
    let needs_physical = [mu, nu, eta].iter().flatten().any(|&(_, p)| p);
    let p = if needs_physical {
        physical(c, f.path, cable)
    } else {
        None
    };
    let (mu, nu, eta) = (mu?, nu?, eta?);
    let mu_value = match (mu.1, p) {
        (false, _) => mu.0,
        (true, Some(p)) => map_spec(mu.0, |m| m / (p.mass_per_m * p.length_m)),
        (true, None) => return None,
    };
    // The physical mass M (a fixed one, where a conversion needs it).
    let mass_kg =
        |p: &crate::model::CableProperties| fixed(mu_value).map(|m| m * p.mass_per_m * p.length_m);
    let coupled = |c: &mut Checker, key: &str, needs: &str| {
        c.fail(
            &f.path(key),
            format!("converts through {needs}, which must then be fixed; give the nondimensional field as a range instead"),
        );
    };
    let nu_value = match (nu.1, p) {
        (false, _) => nu.0,
        (true, Some(p)) => match mass_kg(p) {
            Some(m) => map_spec(nu.0, |k| (k / m).sqrt() / p.omega0_rad_s()),
            None => {
                coupled(c, "stiffness_n_per_m", "the mass");
                return None;
            }
        },
        (true, None) => return None,
    };
    let eta_value = match (eta.1, p) {
        (false, _) => eta.0,
        (true, Some(p)) => match (mass_kg(p), fixed(nu_value)) {
            (Some(m), Some(nu)) => map_spec(eta.0, |cd| cd / (2.0 * m * nu * p.omega0_rad_s())),
            _ => {
                coupled(c, "damping_n_s_per_m", "the mass and the stiffness");
                return None;
            }
        },
        (true, None) => return None,
    };
    Some(vec![
        (ratio.0, mu_value),
        ("freq_ratio", nu_value),
        ("damping_ratio", eta_value),
    ])
}

fn viscous(
    c: &mut Checker,
    f: &Fields,
    cable: Option<&CaseCable>,
) -> Option<Vec<(&'static str, VarSpec)>> {
    let xi = f.either(
        c,
        ("viscous_coef", &limits::VISCOUS_COEF),
        ("damping_n_s_per_m", &DAMPING_N_S_PER_M),
        true,
    );
    let support = f.either(
        c,
        ("support_stiffness", &POSITIVE_STIFFNESS),
        ("support_stiffness_n_per_m", &POSITIVE_N_PER_M),
        false,
    );
    let parallel = f.either(
        c,
        ("parallel_stiffness", &SIGNED_STIFFNESS),
        ("parallel_stiffness_n_per_m", &SIGNED_N_PER_M),
        false,
    );
    let xi = match xi? {
        (x, false) => x,
        (cv, true) => {
            let p = physical(c, &f.path("damping_n_s_per_m"), cable)?;
            map_spec(cv, |cv| crate::model::viscous_coef_from_physical(p, cv))
        }
    };
    let mut params = vec![("viscous_coef", xi)];
    if let Some((k, phys)) = support {
        let k = stiffness(c, &f.path("support_stiffness_n_per_m"), k, phys, cable)?;
        params.push(("support_stiffness", k));
    }
    if let Some((k, phys)) = parallel {
        let k = stiffness(c, &f.path("parallel_stiffness_n_per_m"), k, phys, cable)?;
        params.push(("parallel_stiffness", k));
    }
    Some(params)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CABLE: &str = r#"
        [cable]
        length_m = 93.0
        mass_per_m = 114.09
        tension_n = 5.017e6
        axial_stiffness_n = 3.2e9
        diameter_m = 0.225
    "#;

    fn parse(devices: &str) -> Result<SystemCase, CaseError> {
        parse_system(&format!("{CABLE}\n{devices}"), "test.toml")
    }

    fn paths(e: CaseError) -> Vec<String> {
        e.problems.into_iter().map(|p| p.path).collect()
    }

    #[test]
    fn physical_and_nondimensional_fields_give_the_same_layout() {
        let p = crate::model::CableProperties {
            length_m: 93.0,
            mass_per_m: 114.09,
            tension_n: 5.017e6,
            axial_stiffness_n: 3.2e9,
            inclination_deg: 0.0,
            diameter_m: 0.225,
        };
        let (m, l, t, w0) = (p.mass_per_m, p.length_m, p.tension_n, p.omega0_rad_s());
        let (mu, nu, eta) = (0.01, 0.98, 0.08);
        let mass = mu * m * l;
        let k = mass * (nu * w0).powi(2);
        let cd = 2.0 * mass * eta * nu * w0;
        let xi = 0.9;
        let cv = xi * 2.0 * m * l * w0;
        let nd = parse(&format!(
            "[[devices]]\nkind = \"tmd\"\nposition = 0.45\nmass_ratio = {mu}\nfreq_ratio = {nu}\ndamping_ratio = {eta}\n\
             [[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = {xi}\nsupport_stiffness = 50.0"
        ))
        .unwrap();
        let phys = parse(&format!(
            "[[devices]]\nkind = \"tmd\"\nposition_m = {}\nmass_kg = {mass}\nstiffness_n_per_m = {k}\ndamping_n_s_per_m = {cd}\n\
             [[devices]]\nkind = \"viscous\"\nposition_m = {}\ndamping_n_s_per_m = {cv}\nsupport_stiffness_n_per_m = {}",
            0.45 * l,
            0.02 * l,
            50.0 * t / l
        ))
        .unwrap();
        let s = crate::model::Complex::new(-0.05, 1.1);
        let (a, b) = (
            nd.layout.characteristic(s).f,
            phys.layout.characteristic(s).f,
        );
        assert!((a - b).abs() < 1e-9 * a.abs(), "{a:?} vs {b:?}");
        assert_eq!(nd.devices[0].kind, "tmd");
    }

    #[test]
    fn bad_device_lists_name_the_field() {
        let one = "[[devices]]\nkind = \"viscous\"\nviscous_coef = 1.0\n";
        // Out of range, overlapping, negative mass, unknown kind or field, a range, no path.
        let cases = [
            (format!("{one}position = 1.2"), "devices[0].position"),
            (
                format!("{one}position = 0.3\n[[devices]]\nkind = \"spring\"\nstiffness = 1.0\nposition = 0.3"),
                "devices[1].position",
            ),
            (
                "[[devices]]\nkind = \"tmd\"\nposition = 0.5\nmass_ratio = -0.01\nfreq_ratio = 1.0\ndamping_ratio = 0.1".to_string(),
                "devices[0].mass_ratio",
            ),
            ("[[devices]]\nkind = \"magic\"\nposition = 0.5".to_string(), "devices[0].kind"),
            (format!("{one}position = 0.3\ncolour = 1"), "devices[0].colour"),
            (
                "[[devices]]\nkind = \"viscous\"\nposition = 0.3\nviscous_coef = [0.1, 2.0]".to_string(),
                "devices[0].viscous_coef",
            ),
            (
                "[[devices]]\nkind = \"network\"\nposition = 0.3\nnetwork = \"series(dashpot(0), spring(2))\"".to_string(),
                "devices[0]",
            ),
            (
                "[[devices]]\nkind = \"network\"\nposition = 0.3\nnetwork = \"series(dashpot(1)\"".to_string(),
                "devices[0].network",
            ),
            ("".to_string(), "devices"),
            (
                "[[devices]]\nkind = \"spring\"\nposition = 0.1\nstiffness = -20.0".to_string(),
                "devices",
            ),
            (
                format!("{one}position = 0.3\n[device]\nkind = \"tmd\""),
                "devices",
            ),
        ];
        for (text, path) in cases {
            let e = parse(&text).expect_err(&text);
            assert!(paths(e.clone()).contains(&path.to_string()), "{text}: {e}");
        }
        // Statically unstable: the reason is given.
        let e =
            parse("[[devices]]\nkind = \"spring\"\nposition = 0.1\nstiffness = -20.0").unwrap_err();
        assert!(e.to_string().contains("statically unstable"), "{e}");
    }

    #[test]
    fn a_one_device_case_with_fixed_values_is_a_configuration() {
        let text = format!(
            "{CABLE}\n[device]\nkind = \"tmd\"\n[design]\nposition = 0.5\nmass_ratio = 0.02\nfreq_ratio = 1.0\ndamping_ratio = 0.1\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]"
        );
        let sys = parse_system(&text, "one.toml").unwrap();
        assert_eq!(sys.devices.len(), 1);
        assert_eq!(sys.devices[0].network, Network::tmd(0.02, 1.0, 0.1));
    }

    #[test]
    fn intrinsic_damping_is_the_bare_mode_1_ratio() {
        let text = CABLE.replace(
            "diameter_m = 0.225",
            "diameter_m = 0.225\nintrinsic_damping_ratio = 0.002",
        );
        let sys = parse_system(
            &format!(
                "{text}\n[[devices]]\nkind = \"viscous\"\nposition = 0.02\nviscous_coef = 0.5"
            ),
            "i.toml",
        )
        .unwrap();
        let bare = Layout::new(sys.layout.lambda2, sys.layout.intrinsic, vec![]).unwrap();
        let sp = crate::roots::solve_modes(&bare, 1);
        let z = sp.cable(1).unwrap().zeta().unwrap();
        assert!((z - 0.002).abs() < 1e-9, "{z}");
    }
}
