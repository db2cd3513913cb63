//! A fixed configuration of several devices on one cable, for `modes --system` and
//! `frf --system`: the case file's `[cable]` and its `[[devices]]` tables (or a one-device
//! case's `[device]` and `[design]` with fixed values), checked into a [`System`].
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
//! Every device kind and field is that of a case file ([`super::device`], docs/cases.md):
//! the same reader, with every parameter fixed. A case file's optimisation sections are
//! checked as for `run`; without an `[objective]`, the configuration reports the weakest of
//! cable modes 1–3.

pub use super::device::DeviceTemplate;
use super::types::CaseBending;
use super::types::{CaseCable, CaseError, Problem};
use crate::model::DeviceKind;
use crate::model::Ends;
use crate::model::bare_modes;
use crate::model::network::Network;
use crate::model::system::{System, SystemError};

/// One device as the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct DeviceEntry {
    /// The kind.
    pub kind: DeviceKind,
    /// r = x/L.
    pub position: f64,
    /// The device's network, nondimensional.
    pub network: Network,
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
    /// The cable with its devices, as the characteristic function takes them (c̄ from the intrinsic ratio).
    pub system: System,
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

/// The system of `templates` with parameter values `values` (one list per device) on the
/// scenario's cable; a problem names the field at fault.
pub fn system_at(
    templates: &[DeviceTemplate],
    values: &[Vec<f64>],
    sc: &ScenarioCable,
    check_stable: bool,
) -> Result<System, Problem> {
    let path_of = |index: usize| templates[index].path.clone();
    System::new(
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
            SystemError::Network { index, source } => (path_of(*index), source.to_string()),
            SystemError::Position { index, .. } => {
                (format!("{}.position", path_of(*index)), e.to_string())
            }
            SystemError::Overlap { second, .. } => {
                (format!("{}.position", path_of(*second)), e.to_string())
            }
            SystemError::TooMany(_) => ("devices".into(), e.to_string()),
            SystemError::Cable { .. } => ("cable".into(), e.to_string()),
            SystemError::Bending { .. } => ("cable".into(), e.to_string()),
            SystemError::Unstable { .. } => ("devices".into(), e.to_string()),
        };
        Problem { path, message }
    })
}

/// Parses and checks a configuration's text (every parameter fixed). `source` names it in
/// messages.
pub fn parse_system(text: &str, source: &str) -> Result<SystemCase, CaseError> {
    let file = super::read(text, source, false)?;
    let values: Vec<Vec<f64>> = file.devices.iter().map(DeviceTemplate::nominal).collect();
    system_of(
        file.name,
        (
            &file.cable,
            file.intrinsic_damping_ratio,
            file.bending.as_ref(),
        ),
        &file.devices,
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
    let system = system_at(templates, values, &nominal, true).map_err(|p| CaseError {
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
        system,
    })
}

/// Reads and checks a configuration file.
pub fn load_system(path: &std::path::Path) -> Result<SystemCase, CaseError> {
    let (text, source) = super::read_case_file(path)?;
    parse_system(&text, &source)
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
    fn physical_and_nondimensional_fields_give_the_same_system() {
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
            nd.system.characteristic(s).f,
            phys.system.characteristic(s).f,
        );
        assert!((a - b).abs() < 1e-9 * a.abs(), "{a:?} vs {b:?}");
        assert_eq!(nd.devices[0].kind, DeviceKind::Tmd);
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
        let bare = System::new(sys.system.lambda2, sys.system.intrinsic, vec![]).unwrap();
        let sp = crate::roots::solve_modes(&bare, 1);
        let z = sp.cable(1).unwrap().zeta().unwrap();
        assert!((z - 0.002).abs() < 1e-9, "{z}");
    }
}
