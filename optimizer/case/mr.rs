//! The `[mr]` section checked into [`MrSettings`]: the MR element's force law (docs/model.md §11)
//! and its current levels.

use super::schema::{MrSection, VarValue};
use super::types::MrSettings;
use super::validate::Checker;
use crate::model::limits::{self, Range};
use crate::model::mr::{CurrentLaw, MrModel, SPENCER_1997};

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
const VISCOUS_FIELDS: &[&str] = &["coef_n_s_per_m"];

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
        if !own.contains(&field) {
            c.fail(
                &format!("mr.{field}"),
                format!(
                    "is not a parameter of the {model_key} model (it reads {})",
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
    (ok && !currents_a.is_empty()).then_some(MrSettings { model, currents_a })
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
        other => {
            c.fail(
                "mr.parameters",
                format!("\"{other}\" is not a parameter set (\"spencer-1997\")"),
            );
            None
        }
    };
    let force_scale = c.number(
        "mr.force_scale",
        Some(s.force_scale.unwrap_or(1.0)),
        &limits::MR_FORCE_SCALE,
    );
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
