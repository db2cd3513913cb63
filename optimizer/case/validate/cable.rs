//! The `[cable]` section checked: a physical cable (length, mass, tension or its horizontal
//! part, axial stiffness or E and A, inclination, diameter) or a nondimensional one (λ², ω0),
//! its bending stiffness and its intrinsic damping.

use super::Checker;
use crate::case::rules::{self, show};
use crate::case::schema::CableSection;
use crate::case::types::{CaseBending, CaseCable, Rigidity};
use crate::model::limits;
use crate::model::{CableProperties, Ends};

/// `cable.intrinsic_damping_ratio`: the bare mode-1 ζ of mass-proportional cable damping (0
/// without it); with bending, the beam's mode 1.
pub(super) fn intrinsic_damping(c: &mut Checker, s: Option<&CableSection>) -> f64 {
    let path = "cable.intrinsic_damping_ratio";
    let Some(v) = s.and_then(|s| s.intrinsic_damping_ratio) else {
        return 0.0;
    };
    c.number(path, Some(v), &limits::INTRINSIC_DAMPING_RATIO)
        .unwrap_or(0.0)
}

pub(super) fn cable(c: &mut Checker, s: Option<&CableSection>) -> Option<CaseCable> {
    let Some(s) = s else {
        c.missing("cable", "the [cable] section is missing");
        return None;
    };
    let physical = s.length_m.is_some() || s.mass_per_m.is_some() || s.tension_n.is_some();
    if !physical {
        return nondimensional_cable(c, s);
    }
    if s.lambda2.is_some() {
        c.fail(
            "cable.lambda2",
            "give λ² or the physical data, not both (λ² follows from the data)",
        );
    }
    if s.omega0_rad_s.is_some() {
        c.fail(
            "cable.omega0_rad_s",
            "give ω0 only for a nondimensional cable (it follows from the data)",
        );
    }
    let inclination = c
        .number(
            "cable.inclination_deg",
            s.inclination_deg,
            &limits::INCLINATION_DEG,
        )
        .unwrap_or(0.0);
    let length = c.required("cable.length_m", s.length_m, &limits::LENGTH_M);
    let mass = c.required("cable.mass_per_m", s.mass_per_m, &limits::MASS_PER_M);
    let diameter = c.required("cable.diameter_m", s.diameter_m, &limits::DIAMETER_M);
    let tension = tension(c, s, inclination);
    let ea = axial_stiffness(c, s);
    let cable = CableProperties {
        length_m: length?,
        mass_per_m: mass?,
        tension_n: tension?,
        axial_stiffness_n: ea?,
        inclination_deg: inclination,
        diameter_m: diameter?,
    };
    if let Err(e) = rules::sag_ratio(cable.sag_m(), cable.length_m) {
        c.fail("cable.tension_n", e);
        return None;
    }
    if let Err(e) = rules::lambda2(cable.lambda2(), false) {
        c.fail(
            "cable.axial_stiffness_n",
            format!("the data give λ² = {e}; check EA and the tension"),
        );
        return None;
    }
    Some(CaseCable::Physical(cable))
}

/// The cable's bending stiffness: EI (physical cables) or ξ, with the ends. The beam is
/// modelled taut, so λ² must be 0 (nondimensional) or small enough to neglect (physical) at
/// every tension factor, and ξ must stay in range at every factor (ξ ∝ √T).
pub(super) fn bending(
    c: &mut Checker,
    s: Option<&CableSection>,
    cable: Option<&CaseCable>,
    factors: &[f64],
) -> Option<CaseBending> {
    let s = s?;
    let ends = s.ends.as_deref();
    let rigidity = match (s.flexural_rigidity_n_m2, s.bending_xi) {
        (None, None) => {
            if let Some(e) = ends {
                c.fail(
                    "cable.ends",
                    format!("\"{e}\" is given without flexural_rigidity_n_m2 or bending_xi"),
                );
            }
            return None;
        }
        (Some(_), Some(_)) => {
            c.fail(
                "cable.bending_xi",
                "give flexural_rigidity_n_m2 or bending_xi, not both (ξ = L√(T/EI))",
            );
            return None;
        }
        (Some(ei), None) => {
            let ei = c.number(
                "cable.flexural_rigidity_n_m2",
                Some(ei),
                &limits::FLEXURAL_RIGIDITY_N_M2,
            )?;
            if matches!(cable, Some(CaseCable::Nondimensional { .. })) {
                c.fail(
                    "cable.flexural_rigidity_n_m2",
                    "needs a physical cable (length_m, mass_per_m, tension_n); a nondimensional one takes bending_xi",
                );
                return None;
            }
            Rigidity::Flexural(ei)
        }
        (None, Some(xi)) => match rules::bending_xi(xi) {
            Ok(xi) => Rigidity::Xi(xi),
            Err(e) => {
                c.fail("cable.bending_xi", e);
                return None;
            }
        },
    };
    let path = match rigidity {
        Rigidity::Flexural(_) => "cable.flexural_rigidity_n_m2",
        Rigidity::Xi(_) => "cable.bending_xi",
    };
    let names = Ends::ALL.map(|e| format!("\"{}\"", e.name())).join(" or ");
    let ends = match ends.map(|e| (e, Ends::from_name(e))) {
        Some((_, Some(ends))) => ends,
        Some((other, None)) => {
            c.fail(
                "cable.ends",
                format!("`{other}` is not an end condition; use {names}"),
            );
            return None;
        }
        None => {
            c.missing(
                "cable.ends",
                format!("is missing: bending needs the end conditions ({names})"),
            );
            return None;
        }
    };
    let bending = CaseBending { rigidity, ends };
    let cable = cable?;
    for &f in factors.iter().filter(|f| f.is_finite() && **f > 0.0) {
        let at = if factors.len() > 1 {
            format!(" at tension factor {}", show(f))
        } else {
            String::new()
        };
        if let Err(e) = rules::bending_xi(bending.xi_at(cable, f)) {
            let given = match rigidity {
                Rigidity::Flexural(ei) => format!("EI = {} N·m² gives ", show(ei)),
                Rigidity::Xi(_) => String::new(),
            };
            c.fail(path, format!("{given}{e}{at}"));
            return None;
        }
        let physical = matches!(cable, CaseCable::Physical(_));
        if let Err(e) = rules::lambda2_with_bending(cable.lambda2_at(f), physical) {
            let path = if physical { path } else { "cable.lambda2" };
            c.fail(path, format!("{e}{at}"));
            return None;
        }
    }
    Some(bending)
}

fn nondimensional_cable(c: &mut Checker, s: &CableSection) -> Option<CaseCable> {
    let Some(lambda2) = s.lambda2 else {
        c.missing(
            "cable",
            "give the physical data (length_m, mass_per_m, tension_n, …) or lambda2",
        );
        return None;
    };
    for (key, present) in [
        ("horizontal_tension_n", s.horizontal_tension_n.is_some()),
        ("axial_stiffness_n", s.axial_stiffness_n.is_some()),
        ("youngs_modulus_pa", s.youngs_modulus_pa.is_some()),
        ("area_m2", s.area_m2.is_some()),
        ("inclination_deg", s.inclination_deg.is_some()),
        ("diameter_m", s.diameter_m.is_some()),
    ] {
        if present {
            c.fail(
                &format!("cable.{key}"),
                "belongs to a physical cable: give length_m, mass_per_m and tension_n too, or leave it out",
            );
        }
    }
    if lambda2 == f64::INFINITY {
        // The flag takes inf (modes --lambda2 inf); a case's cable is swept, forced and
        // simulated, which an inextensible cable is not.
        c.fail(
            "cable.lambda2",
            "inf (an inextensible cable) is taken by `modes --lambda2 inf` for one device; a case or system file takes a finite λ² up to 1e6, which is the inextensible limit to any accuracy a design needs",
        );
        return None;
    }
    let lambda2 = c.number("cable.lambda2", Some(lambda2), &limits::LAMBDA2)?;
    let omega0 = c.number("cable.omega0_rad_s", s.omega0_rad_s, &limits::OMEGA0_RAD_S);
    if s.omega0_rad_s.is_some() && omega0.is_none() {
        return None;
    }
    Some(CaseCable::Nondimensional {
        lambda2,
        omega0_rad_s: omega0,
    })
}

fn tension(c: &mut Checker, s: &CableSection, inclination: f64) -> Option<f64> {
    match (s.tension_n, s.horizontal_tension_n) {
        (Some(_), Some(_)) => {
            c.fail(
                "cable.horizontal_tension_n",
                "give tension_n or horizontal_tension_n, not both",
            );
            None
        }
        (Some(t), None) => c.number("cable.tension_n", Some(t), &limits::TENSION_N),
        (None, Some(h)) => c
            .number("cable.horizontal_tension_n", Some(h), &limits::TENSION_N)
            .map(|h| h / inclination.to_radians().cos()),
        (None, None) => {
            c.missing("cable.tension_n", "is missing");
            None
        }
    }
}

fn axial_stiffness(c: &mut Checker, s: &CableSection) -> Option<f64> {
    match (s.axial_stiffness_n, s.youngs_modulus_pa, s.area_m2) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            c.fail(
                "cable.axial_stiffness_n",
                "give axial_stiffness_n or youngs_modulus_pa with area_m2, not both",
            );
            None
        }
        (Some(ea), None, None) => c.number(
            "cable.axial_stiffness_n",
            Some(ea),
            &limits::AXIAL_STIFFNESS_N,
        ),
        (None, Some(e), Some(a)) => {
            let e = c.number(
                "cable.youngs_modulus_pa",
                Some(e),
                &limits::YOUNGS_MODULUS_PA,
            );
            let a = c.number("cable.area_m2", Some(a), &limits::AREA_M2);
            e.zip(a).map(|(e, a)| e * a)
        }
        (None, Some(_), None) => {
            c.missing(
                "cable.area_m2",
                "is missing (youngs_modulus_pa needs area_m2)",
            );
            None
        }
        (None, None, Some(_)) => {
            c.missing(
                "cable.youngs_modulus_pa",
                "is missing (area_m2 needs youngs_modulus_pa)",
            );
            None
        }
        (None, None, None) => {
            c.missing(
                "cable.axial_stiffness_n",
                "is missing (or give youngs_modulus_pa and area_m2)",
            );
            None
        }
    }
}
