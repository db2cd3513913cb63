//! Output documents: the result of `run` and the fabrication specification, and the one
//! writer of every output file and directory ([`write`]).

pub mod charts;
pub mod figures;
pub mod list;
pub mod plots;
pub mod reproduce;
pub mod result;
pub mod sheet;
pub mod spec;
pub mod write;

pub use crate::refine::PhysicalDesign;
pub use result::{BridgeResultDoc, RESULT_FORMAT, ResultDoc, physical, result_doc};
pub use spec::{Spec, SpecError, SweepSummary, build_spec};

use crate::case::Case;
use crate::refine::{Design, nominal_scenario, scenarios};

/// One device to specify: its cable's id in a schedule (None for a single cable), its case
/// (one cable) and its design.
pub struct Device<'a> {
    /// Cable id.
    pub id: Option<String>,
    /// The case of this cable.
    pub case: &'a Case,
    /// The design.
    pub design: &'a Design,
    /// What the design search evaluated, if known.
    pub sweep: Option<SweepSummary>,
    /// Warnings about the design itself to carry into its specification.
    pub warnings: Vec<String>,
}

/// The specification files of one or more devices, ready to write.
pub struct Specification {
    /// One per device.
    pub specs: Vec<Spec>,
    /// (file name, contents), spec.json, spec.csv, spec.md first, then the plots.
    pub files: Vec<(String, Vec<u8>)>,
}

/// The plots of a device, and a warning for each that could not be drawn.
fn plot_files(
    device: &Device,
    prefix: &str,
    amplitude: &spec::amplitude::AmplitudeSpec,
) -> (Vec<(String, Vec<u8>)>, Vec<String>) {
    let case = device.case;
    let mut figures = figures::design_curves(case, device.design);
    figures.push(("root-locus", figures::root_locus(case, device.design)));
    let scens = scenarios(case);
    let nominal = nominal_scenario(&scens);
    let sys = device.design.system(&scens[nominal], nominal);
    figures.push((
        "forced-response",
        figures::forced_response(&sys, case.file.spec.cable_damping).0,
    ));
    figures.push(("amplitude-damping", spec::amplitude::figure(amplitude)));
    let mut drawn = Vec::new();
    let mut failures = Vec::new();
    for (stem, fig) in figures {
        let name = format!("{prefix}{stem}.svg");
        match plots::render_svg(&fig) {
            Ok(svg) => drawn.push((name, svg.into_bytes())),
            Err(e) => failures.push(format!("{name} was not drawn: {e}")),
        }
    }
    (drawn, failures)
}

/// Builds every file of the specification of `devices` (plots included) in memory.
pub fn specification(devices: &[Device], command: &str) -> Result<Specification, SpecError> {
    let batch = devices.len() > 1;
    let mut specs = Vec::with_capacity(devices.len());
    let mut plots = Vec::new();
    for d in devices {
        let mut spec = build_spec(d.case, d.design, command, d.id.clone())?;
        spec.sweep = d.sweep;
        spec.warnings.extend(d.warnings.iter().cloned());
        spec.warnings.extend(d.sweep.and_then(|s| s.warning()));
        let prefix = match (&d.id, batch) {
            (Some(id), true) => format!("{id}-"),
            _ => String::new(),
        };
        // A plot that cannot be drawn is left out, and the specification says why.
        let (drawn, failures) = plot_files(d, &prefix, &spec.amplitude);
        plots.extend(drawn);
        spec.warnings.extend(failures);
        specs.push(spec);
    }
    let md = if batch {
        sheet::schedule_sheet(&specs)
    } else {
        let names: Vec<String> = plots.iter().map(|p| p.0.clone()).collect();
        sheet::data_sheet(&specs[0], &names)
    };
    let mut files = vec![
        (
            "spec.json".to_string(),
            serde_json::to_vec_pretty(&sheet::spec_json(&specs)).expect("JSON serialises"),
        ),
        ("spec.csv".to_string(), sheet::spec_csv(&specs).into_bytes()),
        ("spec.md".to_string(), md.into_bytes()),
    ];
    files.extend(plots);
    Ok(Specification { specs, files })
}
