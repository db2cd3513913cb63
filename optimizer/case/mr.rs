//! The `[mr]` section checked into [`MrSettings`]: the MR element's force law (docs/model.md §11)
//! and its current levels.

use super::schema::{MrSection, VarValue};
use super::types::MrSettings;
use super::validate::Checker;
use crate::model::limits::{self, Range};
use crate::model::mr::{
    BoucWenParams, Coefficients, CurrentLaw, MAX_BOUC_WEN_ROWS, MrModel, SPENCER_1997,
};

/// The fields each model reads (the others are refused, naming the model).
const BINGHAM_FIELDS: &[&str] = &[
    "c0_n_s_per_m",
    "c0_n_s_per_m_per_a",
    "yield_force_n",
    "yield_force_n_per_a",
    "table_current_a",
    "table_c0_n_s_per_m",
    "table_yield_force_n",
];
const BOUC_WEN_FIELDS: &[&str] = &["parameters", "force_scale", "volts_per_a"];
/// The fields of `parameters = "explicit"` (with `force_scale`).
const EXPLICIT_FIELDS: &[&str] = &[
    "parameters",
    "force_scale",
    "alpha_n_per_m",
    "alpha_n_per_m_per_a",
    "c0_n_s_per_m",
    "c0_n_s_per_m_per_a",
    "c1_n_s_per_m",
    "c1_n_s_per_m_per_a",
    "table_current_a",
    "table_alpha_n_per_m",
    "table_c0_n_s_per_m",
    "table_c1_n_s_per_m",
    "k0_n_per_m",
    "k1_n_per_m",
    "gamma_per_m_n",
    "beta_per_m_n",
    "a",
    "n",
    "filter_rate_per_s",
    "max_current_a",
];
const VISCOUS_FIELDS: &[&str] = &["coef_n_s_per_m"];

/// The fields every model may carry: the motion it was fitted to.
const FITTED_FIELDS: &[&str] = &["fitted_max_velocity_m_s", "fitted_max_stroke_m"];

/// The fields of `s` that are set.
fn given(s: &MrSection) -> Vec<&'static str> {
    let set = [
        ("coef_n_s_per_m", s.coef_n_s_per_m.is_some()),
        ("c0_n_s_per_m", s.c0_n_s_per_m.is_some()),
        ("c0_n_s_per_m_per_a", s.c0_n_s_per_m_per_a.is_some()),
        ("yield_force_n", s.yield_force_n.is_some()),
        ("yield_force_n_per_a", s.yield_force_n_per_a.is_some()),
        ("table_current_a", s.table_current_a.is_some()),
        ("table_c0_n_s_per_m", s.table_c0_n_s_per_m.is_some()),
        ("table_yield_force_n", s.table_yield_force_n.is_some()),
        ("parameters", s.parameters.is_some()),
        ("alpha_n_per_m", s.alpha_n_per_m.is_some()),
        ("alpha_n_per_m_per_a", s.alpha_n_per_m_per_a.is_some()),
        ("c1_n_s_per_m", s.c1_n_s_per_m.is_some()),
        ("c1_n_s_per_m_per_a", s.c1_n_s_per_m_per_a.is_some()),
        ("table_alpha_n_per_m", s.table_alpha_n_per_m.is_some()),
        ("table_c1_n_s_per_m", s.table_c1_n_s_per_m.is_some()),
        ("k0_n_per_m", s.k0_n_per_m.is_some()),
        ("k1_n_per_m", s.k1_n_per_m.is_some()),
        ("gamma_per_m_n", s.gamma_per_m_n.is_some()),
        ("beta_per_m_n", s.beta_per_m_n.is_some()),
        ("a", s.a.is_some()),
        ("n", s.n.is_some()),
        ("filter_rate_per_s", s.filter_rate_per_s.is_some()),
        ("max_current_a", s.max_current_a.is_some()),
        (
            "fitted_max_velocity_m_s",
            s.fitted_max_velocity_m_s.is_some(),
        ),
        ("fitted_max_stroke_m", s.fitted_max_stroke_m.is_some()),
        ("force_scale", s.force_scale.is_some()),
        ("volts_per_a", s.volts_per_a.is_some()),
    ];
    set.into_iter()
        .filter(|(_, on)| *on)
        .map(|(k, _)| k)
        .collect()
}

/// The MR element, or None without an `[mr]` section.
pub(super) fn mr_settings(c: &mut Checker, section: Option<&MrSection>) -> Option<MrSettings> {
    let s = section?;
    let Some(model_key) = s.model.as_deref() else {
        c.missing(
            "mr.model",
            "is missing (\"viscous\", \"bingham\" or \"bouc-wen\")",
        );
        return None;
    };
    let own: &[&str] = match model_key {
        "viscous" => VISCOUS_FIELDS,
        "bingham" => BINGHAM_FIELDS,
        "bouc-wen" if s.parameters.as_deref() == Some("explicit") => EXPLICIT_FIELDS,
        "bouc-wen" => BOUC_WEN_FIELDS,
        other => {
            c.fail(
                "mr.model",
                format!("\"{other}\" is not a model (\"viscous\", \"bingham\" or \"bouc-wen\")"),
            );
            return None;
        }
    };
    for field in given(s) {
        if !own.contains(&field) && !FITTED_FIELDS.contains(&field) {
            c.fail(
                &format!("mr.{field}"),
                format!(
                    "is not a parameter of the {model_key} model{} (it reads {})",
                    if own == EXPLICIT_FIELDS {
                        " with parameters = \"explicit\""
                    } else {
                        ""
                    },
                    own.join(", ")
                ),
            );
        }
    }
    let model = match model_key {
        "viscous" => s
            .coef_n_s_per_m
            .map(|v| {
                c.number("mr.coef_n_s_per_m", Some(v), &limits::MR_COEF_N_S_PER_M)
                    .map(|coef_n_s_per_m| MrModel::Viscous { coef_n_s_per_m })
            })
            .unwrap_or(None),
        "bingham" => bingham(c, s),
        _ => bouc_wen(c, s),
    };
    let currents_a = currents(c, s.current_a.as_ref());
    let ok = model.is_some() || (model_key == "viscous" && s.coef_n_s_per_m.is_none());
    let fitted = fitted_motion(c, s);
    (ok && !currents_a.is_empty()).then_some(MrSettings {
        model,
        currents_a,
        fitted,
    })
}

/// `fitted_max_velocity_m_s` and `fitted_max_stroke_m`, both or neither.
fn fitted_motion(c: &mut Checker, s: &MrSection) -> Option<super::types::FittedMotion> {
    let v = c.number(
        "mr.fitted_max_velocity_m_s",
        s.fitted_max_velocity_m_s,
        &limits::FITTED_VELOCITY_M_S,
    );
    let x = c.number(
        "mr.fitted_max_stroke_m",
        s.fitted_max_stroke_m,
        &limits::MAX_STROKE_M,
    );
    match (s.fitted_max_velocity_m_s, s.fitted_max_stroke_m) {
        (Some(_), None) => c.missing(
            "mr.fitted_max_stroke_m",
            "is missing (beside mr.fitted_max_velocity_m_s)",
        ),
        (None, Some(_)) => c.missing(
            "mr.fitted_max_velocity_m_s",
            "is missing (beside mr.fitted_max_stroke_m)",
        ),
        _ => {}
    }
    Some(super::types::FittedMotion {
        max_velocity_m_s: v?,
        max_stroke_m: x?,
    })
}

fn bingham(c: &mut Checker, s: &MrSection) -> Option<MrModel> {
    if let Some(currents) = &s.table_current_a {
        for field in [
            "c0_n_s_per_m",
            "c0_n_s_per_m_per_a",
            "yield_force_n",
            "yield_force_n_per_a",
        ] {
            if given(s).contains(&field) {
                c.fail(
                    &format!("mr.{field}"),
                    "give the table or the affine law, not both",
                );
            }
        }
        let c0 = table(
            c,
            "c0_n_s_per_m",
            currents,
            s.table_c0_n_s_per_m.as_deref(),
            &limits::MR_COEF_N_S_PER_M,
        );
        let fy = table(
            c,
            "yield_force_n",
            currents,
            s.table_yield_force_n.as_deref(),
            &limits::MR_YIELD_FORCE_N,
        );
        return Some(MrModel::Bingham {
            c0: c0?,
            yield_force: fy?,
        });
    }
    for field in ["table_c0_n_s_per_m", "table_yield_force_n"] {
        if given(s).contains(&field) {
            c.fail(&format!("mr.{field}"), "a table needs mr.table_current_a");
        }
    }
    let c0 = affine(
        c,
        "c0_n_s_per_m",
        s.c0_n_s_per_m,
        s.c0_n_s_per_m_per_a,
        &limits::MR_COEF_N_S_PER_M,
        &limits::MR_COEF_PER_A,
    );
    let fy = affine(
        c,
        "yield_force_n",
        s.yield_force_n,
        s.yield_force_n_per_a,
        &limits::MR_YIELD_FORCE_N,
        &limits::MR_YIELD_FORCE_PER_A,
    );
    if s.yield_force_n.is_none() && s.yield_force_n_per_a.is_none() {
        c.missing(
            "mr.yield_force_n",
            "is missing (a Bingham element needs its yield force, or yield_force_n_per_a)",
        );
    }
    Some(MrModel::Bingham {
        c0: c0?,
        yield_force: fy?,
    })
}

/// value(I) = at_zero + per_a·I from two optional fields (an absent one is 0).
fn affine(
    c: &mut Checker,
    name: &str,
    at_zero: Option<f64>,
    per_a: Option<f64>,
    range: &Range,
    slope_range: &Range,
) -> Option<CurrentLaw> {
    let zero = c.number(&format!("mr.{name}"), Some(at_zero.unwrap_or(0.0)), range);
    let slope = c.number(
        &format!("mr.{name}_per_a"),
        Some(per_a.unwrap_or(0.0)),
        slope_range,
    );
    let (zero, slope) = (zero?, slope?);
    Some(if slope == 0.0 {
        CurrentLaw::Fixed(zero)
    } else {
        CurrentLaw::Affine {
            at_zero: zero,
            per_a: slope,
        }
    })
}

fn table(
    c: &mut Checker,
    name: &str,
    currents: &[f64],
    values: Option<&[f64]>,
    range: &Range,
) -> Option<CurrentLaw> {
    let path = format!("mr.table_{name}");
    let Some(values) = values else {
        c.missing(&path, "is missing (one value per mr.table_current_a)");
        return None;
    };
    if currents.len() < 2 || currents.len() > limits::MAX_MR_TABLE_ROWS {
        c.fail(
            "mr.table_current_a",
            format!(
                "has {} rows: a table needs 2..={}",
                currents.len(),
                limits::MAX_MR_TABLE_ROWS
            ),
        );
        return None;
    }
    if values.len() != currents.len() {
        c.fail(
            &path,
            format!(
                "has {} values for {} currents",
                values.len(),
                currents.len()
            ),
        );
        return None;
    }
    let mut rows = Vec::with_capacity(values.len());
    let mut ok = true;
    for (k, (&i, &v)) in currents.iter().zip(values).enumerate() {
        let i = c.number(
            &format!("mr.table_current_a[{k}]"),
            Some(i),
            &limits::COIL_CURRENT_A,
        );
        let v = c.number(&format!("{path}[{k}]"), Some(v), range);
        match (i, v) {
            (Some(i), Some(v)) => rows.push((i, v)),
            _ => ok = false,
        }
    }
    if ok && rows.windows(2).any(|w| w[1].0 <= w[0].0) {
        c.fail(
            "mr.table_current_a",
            format!("{currents:?} must increase strictly"),
        );
        return None;
    }
    ok.then_some(CurrentLaw::Table(rows))
}

fn bouc_wen(c: &mut Checker, s: &MrSection) -> Option<MrModel> {
    let params = match s.parameters.as_deref().unwrap_or("spencer-1997") {
        "spencer-1997" => Some(SPENCER_1997),
        "explicit" => explicit(c, s),
        other => {
            c.fail(
                "mr.parameters",
                format!("\"{other}\" is not a parameter set (\"spencer-1997\" or \"explicit\")"),
            );
            None
        }
    };
    let force_scale = c.number(
        "mr.force_scale",
        Some(s.force_scale.unwrap_or(1.0)),
        &limits::MR_FORCE_SCALE,
    );
    // An explicit set is in the current itself (u = I).
    let volts_per_a = c.number(
        "mr.volts_per_a",
        Some(s.volts_per_a.unwrap_or(1.0)),
        &limits::VOLTS_PER_A,
    );
    Some(MrModel::BoucWen {
        params: params?,
        force_scale: force_scale?,
        volts_per_a: volts_per_a?,
    })
}

/// The current levels: one number, or a list (default: 0 A alone).
fn currents(c: &mut Checker, value: Option<&VarValue>) -> Vec<f64> {
    let list = match value {
        None => vec![0.0],
        Some(VarValue::Fixed(v)) => vec![*v],
        Some(VarValue::Range(v)) => v.clone(),
    };
    if list.is_empty() || list.len() > limits::MAX_CURRENT_LEVELS {
        c.fail(
            "mr.current_a",
            format!(
                "has {} levels: give 1..={}",
                list.len(),
                limits::MAX_CURRENT_LEVELS
            ),
        );
        return Vec::new();
    }
    let checked: Vec<Option<f64>> = list
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let path = if list.len() == 1 && matches!(value, Some(VarValue::Fixed(_))) {
                "mr.current_a".to_string()
            } else {
                format!("mr.current_a[{k}]")
            };
            c.number(&path, Some(i), &limits::COIL_CURRENT_A)
        })
        .collect();
    checked
        .into_iter()
        .collect::<Option<Vec<f64>>>()
        .unwrap_or_default()
}

/// `parameters = "explicit"`: Spencer's model with its coefficients in the current, affine
/// (`alpha_n_per_m` + `alpha_n_per_m_per_a`·I, …) or a table (`table_current_a`,
/// `table_alpha_n_per_m`, `table_c0_n_s_per_m`, `table_c1_n_s_per_m`), the command being the
/// current (A).
fn explicit(c: &mut Checker, s: &MrSection) -> Option<BoucWenParams> {
    let required = |c: &mut Checker, name: &str, v: Option<f64>, range: &Range| {
        if v.is_none() {
            c.missing(
                &format!("mr.{name}"),
                "is missing (an explicit Bouc–Wen set needs it)",
            );
        }
        c.number(&format!("mr.{name}"), v, range)
    };
    let k0 = required(c, "k0_n_per_m", s.k0_n_per_m, &limits::BW_STIFFNESS_N_PER_M);
    let k1 = c.number(
        "mr.k1_n_per_m",
        Some(s.k1_n_per_m.unwrap_or(0.0)),
        &limits::BW_STIFFNESS_N_PER_M,
    );
    let gamma = required(c, "gamma_per_m_n", s.gamma_per_m_n, &limits::BW_GAMMA_BETA);
    let beta = required(c, "beta_per_m_n", s.beta_per_m_n, &limits::BW_GAMMA_BETA);
    let a = required(c, "a", s.a, &limits::BW_A);
    let n = required(c, "n", s.n, &limits::BW_EXPONENT);
    let filter_rate = c.number(
        "mr.filter_rate_per_s",
        Some(s.filter_rate_per_s.unwrap_or(SPENCER_1997.filter_rate)),
        &limits::BW_FILTER_RATE_PER_S,
    );
    if let (Some(g), Some(b)) = (gamma, beta)
        && (g < b.abs() || g + b <= 0.0)
    {
        // With γ < |β| the hysteretic part can return more work than it took.
        c.fail(
            "mr.gamma_per_m_n",
            format!(
                "{g} must be at least |β| = {} and γ + β > 0 (a dissipative loop)",
                b.abs()
            ),
        );
    }
    let (coefficients, max_command) = if let Some(currents) = &s.table_current_a {
        explicit_table(c, s, currents)?
    } else {
        explicit_affine(c, s)?
    };
    Some(BoucWenParams {
        coefficients,
        k0: k0?,
        k1: k1?,
        gamma: gamma?,
        beta: beta?,
        a: a?,
        n: n?,
        filter_rate: filter_rate?,
        max_command_v: max_command,
        command_unit: "A",
    })
}

/// An explicit Bouc–Wen set's affine law in the current: each coefficient at 0 A and its
/// rise per ampere, and the current it holds to (`identify mr` writes these names).
pub const EXPLICIT_AFFINE_FIELDS: [&str; 7] = [
    "alpha_n_per_m",
    "alpha_n_per_m_per_a",
    "c0_n_s_per_m",
    "c0_n_s_per_m_per_a",
    "c1_n_s_per_m",
    "c1_n_s_per_m_per_a",
    "max_current_a",
];

fn explicit_table(c: &mut Checker, s: &MrSection, currents: &[f64]) -> Option<(Coefficients, f64)> {
    for field in EXPLICIT_AFFINE_FIELDS {
        if given(s).contains(&field) {
            c.fail(
                &format!("mr.{field}"),
                "give the table or the affine law, not both",
            );
        }
    }
    if currents.len() > MAX_BOUC_WEN_ROWS {
        c.fail(
            "mr.table_current_a",
            format!(
                "has {} rows: a Bouc–Wen table holds 2..={MAX_BOUC_WEN_ROWS}",
                currents.len()
            ),
        );
        return None;
    }
    let columns = [
        (
            "alpha_n_per_m",
            s.table_alpha_n_per_m.as_deref(),
            &limits::BW_ALPHA_N_PER_M,
        ),
        (
            "c0_n_s_per_m",
            s.table_c0_n_s_per_m.as_deref(),
            &limits::MR_COEF_N_S_PER_M,
        ),
        (
            "c1_n_s_per_m",
            s.table_c1_n_s_per_m.as_deref(),
            &limits::MR_COEF_N_S_PER_M,
        ),
    ];
    let laws: Vec<Option<CurrentLaw>> = columns
        .into_iter()
        .map(|(name, values, range)| table(c, name, currents, values, range))
        .collect();
    let laws: Vec<Vec<(f64, f64)>> = laws
        .into_iter()
        .map(|l| match l? {
            CurrentLaw::Table(rows) => Some(rows),
            _ => None,
        })
        .collect::<Option<_>>()?;
    let rows: Vec<[f64; 4]> = (0..currents.len())
        .map(|k| [laws[0][k].0, laws[0][k].1, laws[1][k].1, laws[2][k].1])
        .collect();
    if let Some(k) = rows.iter().position(|r| r[2] + r[3] <= 0.0) {
        c.fail(
            &format!("mr.table_c1_n_s_per_m[{k}]"),
            "c0 + c1 must be positive at every current",
        );
        return None;
    }
    let top = rows[rows.len() - 1][0];
    Some((Coefficients::table(&rows)?, top))
}

fn explicit_affine(c: &mut Checker, s: &MrSection) -> Option<(Coefficients, f64)> {
    for field in [
        "table_alpha_n_per_m",
        "table_c0_n_s_per_m",
        "table_c1_n_s_per_m",
    ] {
        if given(s).contains(&field) {
            c.fail(&format!("mr.{field}"), "a table needs mr.table_current_a");
        }
    }
    let top = c.number(
        "mr.max_current_a",
        Some(s.max_current_a.unwrap_or(limits::COIL_CURRENT_A.max)),
        &limits::COIL_CURRENT_A,
    );
    let mut pair = |name: &str, at_zero: Option<f64>, per_a: Option<f64>, range: &Range| {
        if at_zero.is_none() {
            c.missing(
                &format!("mr.{name}"),
                "is missing (an explicit Bouc–Wen set needs it)",
            );
        }
        let a = c.number(&format!("mr.{name}"), at_zero, range);
        let b = c.number(
            &format!("mr.{name}_per_a"),
            Some(per_a.unwrap_or(0.0)),
            &limits::BW_SLOPE_PER_A,
        );
        Some((a?, b?))
    };
    let alpha = pair(
        "alpha_n_per_m",
        s.alpha_n_per_m,
        s.alpha_n_per_m_per_a,
        &limits::BW_ALPHA_N_PER_M,
    );
    let c0 = pair(
        "c0_n_s_per_m",
        s.c0_n_s_per_m,
        s.c0_n_s_per_m_per_a,
        &limits::MR_COEF_N_S_PER_M,
    );
    let c1 = pair(
        "c1_n_s_per_m",
        s.c1_n_s_per_m,
        s.c1_n_s_per_m_per_a,
        &limits::MR_COEF_N_S_PER_M,
    );
    let (alpha, c0, c1, top) = (alpha?, c0?, c1?, top?);
    let law = Coefficients::Affine { alpha, c0, c1 };
    let end = law.at(top);
    for (name, value) in [
        ("alpha_n_per_m", end.alpha),
        ("c0_n_s_per_m", end.c0),
        ("c1_n_s_per_m", end.c1),
    ] {
        if value < 0.0 {
            c.fail(
                &format!("mr.{name}_per_a"),
                format!("makes {name} {value} at mr.max_current_a = {top} A: it must stay ≥ 0"),
            );
            return None;
        }
    }
    if end.c0 + end.c1 <= 0.0 || c0.0 + c1.0 <= 0.0 {
        c.fail(
            "mr.c1_n_s_per_m",
            "c0 + c1 must be positive at every current",
        );
        return None;
    }
    Some((law, top))
}

/// A file holding an `[mr]` section alone (what `identify mr` writes as mr.toml), read by the
/// case's own rules; `source` names it in the errors.
pub fn read_mr_file(text: &str, source: &str) -> Result<MrSettings, super::CaseError> {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct OnlyMr {
        mr: Option<MrSection>,
    }
    let fail = |path: &str, message: String| super::CaseError {
        file: source.into(),
        problems: vec![super::types::Problem {
            path: path.into(),
            message,
        }],
    };
    let file: OnlyMr = toml::from_str(text)
        .map_err(|e| fail("file", format!("is not an [mr] section: {}", e.message())))?;
    let Some(section) = file.mr else {
        return Err(fail(
            "mr",
            "is missing (the file holds no [mr] section)".into(),
        ));
    };
    let mut c = Checker::new(Default::default());
    let settings = mr_settings(&mut c, Some(&section));
    match settings {
        Some(s) if c.problems().is_empty() => Ok(s),
        _ => Err(super::CaseError {
            file: source.into(),
            problems: c.into_problems(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(body: &str) -> Result<MrSettings, String> {
        read_mr_file(&format!("[mr]\n{body}"), "t.toml").map_err(|e| e.to_string())
    }

    const SHAPE: &str =
        "k0_n_per_m = 250\nk1_n_per_m = 3\ngamma_per_m_n = 9e8\nbeta_per_m_n = 7e8\na = 1\nn = 2\n";

    #[test]
    fn an_explicit_bouc_wen_set_reads_as_a_table_or_an_affine_law() {
        let table = read(&format!(
            "model = \"bouc-wen\"\nparameters = \"explicit\"\ntable_current_a = [0, 0.5]\ntable_alpha_n_per_m = [2e5, 3.8e6]\ntable_c0_n_s_per_m = [100, 160]\ntable_c1_n_s_per_m = [1300, 1360]\n{SHAPE}current_a = [0, 0.25, 0.5]\n"
        ))
        .unwrap();
        let e = table.model.unwrap().at(0.25);
        let crate::model::mr::MrElement::BoucWen { params, command_v } = e else {
            panic!("{e:?}")
        };
        // The command is the current; α halfway between the rows.
        assert_eq!(command_v, 0.25);
        assert!((params.coefficients.at(0.25).alpha - 2.0e6).abs() < 1e-6);
        assert_eq!(params.max_command_v, 0.5);
        assert_eq!(table.currents_a, vec![0.0, 0.25, 0.5]);
        let affine = read(&format!(
            "model = \"bouc-wen\"\nparameters = \"explicit\"\nalpha_n_per_m = 2e5\nalpha_n_per_m_per_a = 7.2e6\nc0_n_s_per_m = 100\nc1_n_s_per_m = 1300\nmax_current_a = 0.5\n{SHAPE}"
        ))
        .unwrap();
        let MrModel::BoucWen { params, .. } = affine.model.unwrap() else {
            panic!()
        };
        assert!((params.coefficients.at(0.5).alpha - 3.8e6).abs() < 1e-6);
    }

    #[test]
    fn explicit_sets_that_are_not_dissipative_or_mixed_are_refused_by_field() {
        let refused = |body: &str, want: &str| {
            let e = read(body).unwrap_err();
            assert!(e.contains(want), "{want}: {e}");
        };
        let head = "model = \"bouc-wen\"\nparameters = \"explicit\"\n";
        refused(
            &format!(
                "{head}alpha_n_per_m = 1e5\nc0_n_s_per_m = 1\nc1_n_s_per_m = 1\n{}",
                SHAPE.replace("gamma_per_m_n = 9e8", "gamma_per_m_n = 1e8")
            ),
            "mr.gamma_per_m_n",
        );
        refused(
            &format!(
                "{head}alpha_n_per_m = 1e5\nc0_n_s_per_m = 1\nc1_n_s_per_m = 1\nc1_n_s_per_m_per_a = -10\nmax_current_a = 1\n{SHAPE}"
            ),
            "mr.c1_n_s_per_m_per_a",
        );
        refused(
            &format!(
                "{head}alpha_n_per_m = 1e5\ntable_current_a = [0, 1]\ntable_alpha_n_per_m = [1, 2]\ntable_c0_n_s_per_m = [1, 1]\ntable_c1_n_s_per_m = [1, 1]\n{SHAPE}"
            ),
            "give the table or the affine law",
        );
        refused(
            &format!(
                "{head}alpha_n_per_m = 1e5\nc0_n_s_per_m = 1\nc1_n_s_per_m = 1\nvolts_per_a = 2\n{SHAPE}"
            ),
            "mr.volts_per_a",
        );
        refused(
            &format!("{head}alpha_n_per_m = 1e5\nc0_n_s_per_m = 1\n"),
            "mr.c1_n_s_per_m",
        );
        refused(
            "model = \"bouc-wen\"\nparameters = \"mine\"\n",
            "mr.parameters",
        );
        refused("[other]\n", "is not an [mr] section");
        refused(
            "model = \"bingham\"\nyield_force_n = 10\nfitted_max_velocity_m_s = 0.3\n",
            "mr.fitted_max_stroke_m",
        );
        let fitted = read(
            "model = \"bingham\"\nyield_force_n = 10\nfitted_max_velocity_m_s = 0.3\nfitted_max_stroke_m = 0.01\n",
        )
        .unwrap();
        assert_eq!(fitted.fitted.unwrap().max_velocity_m_s, 0.3);
    }
}
