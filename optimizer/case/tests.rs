//! Unit tests of `case` (moved beside it: over 300 lines).

use super::*;

const MINIMAL: &str = r#"
    [cable]
    length_m = 93.0
    mass_per_m = 114.09
    tension_n = 5.017e6
    axial_stiffness_n = 3.2e9
    inclination_deg = 0.0
    diameter_m = 0.225
    [environment]
    air_density = 1.29
    [device]
    kind = "tmd"
    [design]
    position = 0.5
    mass_ratio = 0.02
    freq_ratio = [0.8, 1.2]
    damping_ratio = [0.01, 0.5]
    [objective]
    kind = "max-min-damping"
    modes = [0, 1]
"#;

#[test]
fn the_issues_minimal_case_parses() {
    let case = parse(MINIMAL, "minimal.toml").unwrap();
    assert_eq!(case.file.name, "minimal");
    assert_eq!(case.vars.len(), 4);
    assert_eq!(case.free().count(), 2);
    assert_eq!(case.file.objective.modes, vec![0, 1]);
    assert_eq!(case.file.tension_factors, vec![1.0]);
    assert!(case.file.requirement.is_none());
    assert_eq!(case.file.modes, 5);
}

#[test]
fn bending_is_read_and_checked() {
    // The example cable's λ² = 0.27 is too large to neglect: a short stay instead.
    let short = MINIMAL
        .replace("93.0", "50.0")
        .replace("114.09", "50.0")
        .replace("5.017e6", "3.0e6")
        .replace("3.2e9", "1.2e9");
    let with = |extra: &str| {
        short.replace(
            "diameter_m = 0.225",
            &format!("diameter_m = 0.225\n{extra}"),
        )
    };
    let case = parse(
        &with("flexural_rigidity_n_m2 = 9e5\nends = \"clamped\""),
        "s.toml",
    )
    .unwrap();
    let (xi, ends) = case.bending_at(1.0).unwrap();
    assert!((xi - 50.0 * (3.0e6f64 / 9e5).sqrt()).abs() < 1e-12);
    assert_eq!(ends, crate::model::Ends::Clamped);
    assert!((case.bending_at(1.21).unwrap().0 / xi - 1.1).abs() < 1e-12);
    let refused = |extra: &str, path: &str, says: &str| {
        let e = parse(&with(extra), "s.toml").unwrap_err();
        assert!(
            e.problems
                .iter()
                .any(|p| p.path == path && p.message.contains(says)),
            "{extra}: {e}"
        );
    };
    refused("bending_xi = 40", "cable.ends", "is missing");
    refused("ends = \"hinged\"", "cable.ends", "without");
    refused(
        "bending_xi = 40\nends = \"pinned\"",
        "cable.ends",
        "not an end condition",
    );
    refused(
        "bending_xi = 40\nflexural_rigidity_n_m2 = 9e5\nends = \"hinged\"",
        "cable.bending_xi",
        "not both",
    );
    refused(
        "bending_xi = 4\nends = \"hinged\"",
        "cable.bending_xi",
        "= 4 is outside",
    );
    refused(
        "flexural_rigidity_n_m2 = -1\nends = \"hinged\"",
        "cable.flexural_rigidity_n_m2",
        "-1",
    );
    refused(
        "flexural_rigidity_n_m2 = 1e-3\nends = \"hinged\"",
        "cable.flexural_rigidity_n_m2",
        "EI = 0.001 N·m² gives ξ",
    );
    let sagging = MINIMAL.replace(
        "diameter_m = 0.225",
        "diameter_m = 0.225\nbending_xi = 40\nends = \"clamped\"",
    );
    let e = parse(&sagging, "s.toml").unwrap_err();
    assert!(e.to_string().contains("too large to neglect"), "{e}");
    let nondim = "[cable]\nlambda2 = 0.5\nbending_xi = 40\nends = \"clamped\"\n[device]\nkind = \"viscous\"\n\
                  [design]\nposition = 0.03\nviscous_coef = [0.1, 20]\n[objective]\nkind = \"max-min-damping\"\nmodes = [1]\n";
    let e = parse(nondim, "n.toml").unwrap_err();
    assert_eq!(e.problems[0].path, "cable.lambda2", "{e}");
    let e = parse(
        &nondim
            .replace("lambda2 = 0.5", "lambda2 = 0")
            .replace("bending_xi = 40", "bending_xi = 5.2")
            .replace(
                "[objective]",
                "[robust]\ntension_factors = [0.8, 1.0]\n[objective]",
            ),
        "n.toml",
    )
    .unwrap_err();
    assert!(e.to_string().contains("at tension factor 0.8"), "{e}");
}

/// A value of `kind`, as a file would give it.
fn value_of(kind: Kind) -> toml::Value {
    match kind {
        Kind::Number | Kind::Var => toml::Value::Float(1.0),
        Kind::Integer => toml::Value::Integer(1),
        Kind::Text => toml::Value::String("x".into()),
        Kind::Bool => toml::Value::Boolean(true),
        Kind::IntList => toml::Value::Array(vec![toml::Value::Integer(1)]),
        Kind::NumberList | Kind::Factors => toml::Value::Array(vec![toml::Value::Float(1.0)]),
    }
}

#[test]
fn every_declared_field_deserialises_with_a_value_of_its_kind() {
    // The shape check trusts each field's declared kind: a value of that kind must
    // deserialise into the field's type, in every section and every device kind.
    let mut doc = toml::Table::new();
    doc.insert("name".into(), toml::Value::String("n".into()));
    doc.insert("description".into(), toml::Value::String("d".into()));
    for (section, fields) in CaseFile::SECTIONS {
        let t: toml::Table = fields
            .iter()
            .map(|(f, k)| (f.to_string(), value_of(*k)))
            .collect();
        doc.insert((*section).into(), toml::Value::Table(t));
    }
    CaseFile::deserialize(toml::Value::Table(doc)).expect("every section field deserialises");
    for (kind, fields) in schema::DeviceFields::KINDS {
        let mut t: toml::Table = fields
            .iter()
            .map(|(f, k)| (f.to_string(), value_of(*k)))
            .collect();
        t.insert("kind".into(), toml::Value::String(kind.to_string()));
        let entry = schema::DeviceFields::deserialize(toml::Value::Table(t))
            .unwrap_or_else(|e| panic!("{kind}: {e}"));
        // The schema's names are the one kind enum's, which a result serialises.
        assert_eq!(entry.kind().key(), *kind);
        let json = serde_json::to_string(&entry.kind()).unwrap();
        assert_eq!(json, format!("\"{kind}\""));
        assert_eq!(crate::model::DeviceKind::from_key(kind), Some(entry.kind()));
    }
    let listed: Vec<&str> = schema::DeviceFields::KINDS
        .iter()
        .map(|(k, _)| *k)
        .collect();
    let kinds: Vec<&str> = crate::model::DeviceKind::ALL.map(|k| k.key()).to_vec();
    assert_eq!(listed, kinds);
    for k in crate::model::ClosedKind::ALL {
        assert_eq!(crate::model::DeviceKind::from(k).key(), k.key());
    }
}

#[test]
fn all_problems_are_reported_at_once_with_their_paths() {
    let bad = r#"
        [cable]
        length_m = 93.0
        mass_per_m = 114.09
        tension_n = -5.0
        axial_stiffness_n = 3.2e9
        diameter_m = 0.225
        colour = "red"
        [device]
        kind = "tmd"
        [design]
        position = 1.5
        mass_ratio = 0.02
        mass_kg = 200
        freq_ratio = [1.2, 0.8]
        damping_ratio = "high"
        [objective]
        kind = "max-min-damping"
        modes = [0, 1]
        [extras]
        x = 1
    "#;
    let e = parse(bad, "bad.toml").unwrap_err();
    let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
    for expected in [
        "cable.colour",
        "design.damping_ratio",
        "extras",
        "cable.tension_n",
        "design.position",
        "design.mass_kg",
        "design.freq_ratio",
    ] {
        assert!(
            paths.contains(&expected),
            "{expected} missing from {paths:?}\n{e}"
        );
    }
    let text = e.to_string();
    assert!(
        text.contains("1.5") && text.contains("-5") && text.contains("[1.2, 0.8]"),
        "{text}"
    );
}

#[test]
fn physical_design_variables_convert() {
    let text = MINIMAL
        .replace("position = 0.5", "position_m = 46.5")
        .replace("mass_ratio = 0.02", "mass_kg = 212.2074")
        .replace(
            "freq_ratio = [0.8, 1.2]",
            "stiffness_n_per_m = [6000.0, 15000.0]",
        );
    let case = parse(&text, "p.toml").unwrap();
    assert!((case.var(VarName::Position).unwrap().spec.nominal() - 0.5).abs() < 1e-12);
    assert!((case.var(VarName::MassRatio).unwrap().spec.nominal() - 0.02).abs() < 1e-9);
    // K = 10 648.4 N/m is ν = 1 for this cable (docs/model.md §8).
    let VarSpec::Free { lo, hi } = case.var(VarName::FreqRatio).unwrap().spec else {
        panic!()
    };
    assert!(lo < 1.0 && hi > 1.0 && (lo - (6000.0f64 / 10648.4).sqrt()).abs() < 1e-4);
}

#[test]
fn a_spring_rate_range_with_a_free_mass_is_refused() {
    let text = MINIMAL
        .replace("mass_ratio = 0.02", "mass_ratio = [0.01, 0.05]")
        .replace(
            "freq_ratio = [0.8, 1.2]",
            "stiffness_n_per_m = [6000.0, 15000.0]",
        );
    let e = parse(&text, "k.toml").unwrap_err();
    assert!(
        e.problems
            .iter()
            .any(|p| p.path == "design.stiffness_n_per_m" && p.message.contains("fixed mass"))
    );
}

#[test]
fn a_cable_field_of_the_wrong_type_is_one_problem_not_a_panic() {
    // Found by the fuzzer (tests/fuzz.rs): `length_m = []`.
    let text = MINIMAL.replace("length_m = 93.0", "length_m = []");
    let e = parse(&text, "f.toml").unwrap_err();
    let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
    assert_eq!(paths, vec!["cable.length_m"], "{e}");
}

#[test]
fn syntax_errors_and_missing_sections() {
    assert_eq!(
        parse("[cable", "s.toml").unwrap_err().problems[0].path,
        "file"
    );
    let paths_of = |text: &str| -> Vec<String> {
        let e = parse(text, "empty.toml").unwrap_err();
        e.problems.into_iter().map(|p| p.path).collect()
    };
    let paths = paths_of("name = \"x\"");
    assert!(
        paths.contains(&"cable".into()) && paths.contains(&"devices".into()),
        "{paths:?}"
    );
    // Half of the one-device form: the other half is missing.
    assert!(paths_of("[device]\nkind = \"tmd\"").contains(&"design".into()));
    assert!(paths_of("[design]\nposition = 0.5").contains(&"device.kind".into()));
}

#[test]
fn robust_and_requirement_sections() {
    let text = format!(
        "{MINIMAL}\n[robust]\ntension_factors = {{ from = 0.95, to = 1.05, count = 3 }}\nadaptive_damping = true\n[requirement]\nscruton = 10\n"
    );
    let case = parse(&text, "r.toml").unwrap();
    assert_eq!(case.file.tension_factors.len(), 3);
    assert!((case.file.tension_factors[2] - 1.05).abs() < 1e-12);
    assert!(case.file.adaptive_damping);
    let req = case.file.requirement.unwrap();
    assert!((req.zeta * 100.0 - 0.572).abs() < 0.001);
}

#[test]
fn the_one_device_form_is_a_one_entry_device_list() {
    // [device] + [design] and the same device as [[devices]] are read by one reader: the
    // same template (apart from its path), the same sections.
    let list = MINIMAL
        .replace(
            "[device]\n    kind = \"tmd\"\n    [design]",
            "[[devices]]\n    kind = \"tmd\"",
        )
        .replace("[environment]\n    air_density = 1.29\n", "")
        .replace("modes = [0, 1]", "modes = [1, 2]");
    // (Mode 0, one TMD's damper mode, is the one-device pipeline's alone.)
    let one = MINIMAL
        .replace("[environment]\n    air_density = 1.29\n", "")
        .replace("modes = [0, 1]", "modes = [1, 2]");
    assert_ne!(list, one, "the replacement took");
    let a = devices::parse_list_design(&one, "one.toml").unwrap();
    let b = devices::parse_list_design(&list, "list.toml").unwrap();
    assert_eq!(a.devices.len(), 1);
    assert_eq!(a.devices[0].path, "design");
    assert_eq!(b.devices[0].path, "devices[0]");
    assert_eq!(a.devices[0].params, b.devices[0].params);
    assert_eq!(
        (a.objective, a.tension_factors),
        (b.objective, b.tension_factors)
    );
    // The one-device case's variables are the template's parameters.
    let case = parse(&one, "one.toml").unwrap();
    let vars: Vec<(VarName, VarSpec)> = case.vars.iter().map(|v| (v.name, v.spec)).collect();
    assert_eq!(vars, a.devices[0].params);
    // The one-device reader refuses the list, naming the commands that read it.
    let e = parse(&list, "list.toml").unwrap_err();
    assert_eq!(e.problems[0].path, "devices", "{e}");
}

#[test]
fn a_fixed_configuration_needs_no_objective_and_a_case_to_optimise_does() {
    let fixed = MINIMAL
        .replace("freq_ratio = [0.8, 1.2]", "freq_ratio = 1.0")
        .replace("damping_ratio = [0.01, 0.5]", "damping_ratio = 0.1");
    let cut = |text: &str| text[..text.find("[objective]").expect("MINIMAL has one")].to_string();
    assert_ne!(fixed, MINIMAL, "the replacement took");
    let case = parse(&cut(&fixed), "fixed.toml").unwrap();
    assert_eq!(case.file.objective.modes, vec![1, 2, 3]);
    let e = parse(&cut(MINIMAL), "free.toml").unwrap_err();
    assert_eq!(e.problems[0].path, "objective", "{e}");
}

#[test]
fn devices_fixed_at_one_position_are_refused_when_the_case_is_read() {
    // Free parameters elsewhere do not help: no design of the case can be built.
    let list = MINIMAL
        .replace(
            "[device]\n    kind = \"tmd\"\n    [design]",
            "[[devices]]\n    kind = \"tmd\"",
        )
        .replace("modes = [0, 1]", "modes = [1]")
        .replace(
            "[objective]",
            "[[devices]]\n    kind = \"viscous\"\n    position_m = 46.5\n    viscous_coef = 0.3\n    [objective]",
        );
    let e = devices::parse_list_design(&list, "overlap.toml").unwrap_err();
    assert_eq!(e.problems.len(), 1, "{e}");
    assert_eq!(e.problems[0].path, "devices[1].position", "{e}");
    assert!(
        e.problems[0].message.contains("devices[0] and devices[1]"),
        "{e}"
    );
    // Apart by more than the spacing: read.
    let apart = list.replace("position_m = 46.5", "position_m = 46.6");
    assert!(devices::parse_list_design(&apart, "apart.toml").is_ok());
}
