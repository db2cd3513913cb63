//! `simulate`'s flags as a [`Request`], planned on the input's design by
//! [`crate::simulate::plan`] (every run decided and refused before anything runs); the
//! adaptive law's schedule from the specification's amplitude study.

use super::input::load;
use crate::case::Case;
use crate::cli::Given;
use crate::cli::args::SimulateArgs;
use crate::cli::error::CliError;
use crate::cli::spec::ListEntry;
use crate::design::Design;
use crate::simulate::plan::{Plan, PlanError, Request};

/// The request the flags make: the values as given, and `None` where a defaulted flag was
/// left out (so that the plan can refuse a flag that does not apply).
fn request(a: &SimulateArgs, given: &Given) -> Request {
    Request {
        mr_model: a.mr_model,
        yield_force_n: a.yield_force_n,
        mr_c0_n_s_per_m: a.mr_c0_n_s_per_m,
        current_a: a.current_a,
        control: a.control.clone(),
        excitation: a.excitation,
        mode: a.mode,
        amplitude_m: a.amplitude_m,
        release: given.has("release").then_some(a.release),
        force_n: given.has("force_n").then_some(a.force_n),
        frequency_hz: a.frequency_hz,
        load_position_m: a.load_position_m,
        from_hz: a.from_hz,
        to_hz: a.to_hz,
        steps: given.has("steps").then_some(a.steps),
        duration_s: a.duration_s,
        shapes: a.shapes,
        cable_damping_ratio: given
            .has("cable_damping_ratio")
            .then_some(a.cable_damping_ratio),
        lqr_weight: a.lqr_weight,
        seed: a.seed,
        batch: a.batch,
        amplitudes_m: a.amplitudes_m.clone(),
        forces_n: a.forces_n.clone(),
        currents_a: a.currents_a.clone(),
        seeds: a.seeds.clone(),
    }
}

impl From<PlanError> for CliError {
    fn from(e: PlanError) -> Self {
        match e {
            PlanError::Input(m) => CliError::Input(m),
            PlanError::Failed(m) => CliError::Other(anyhow::anyhow!(m)),
        }
    }
}

/// Reads the input and plans its runs; `writes`: the runs keep their histories (`--out`).
pub(super) fn plan(a: &SimulateArgs, given: &Given, writes: bool) -> Result<Plan, CliError> {
    let (input, entry) = load(a)?;
    let (case, design) = (input.0.clone(), input.1.clone());
    let schedule = || match &entry {
        None => one_device_schedule(&case, &design),
        Some(e) => list_schedule(e),
    };
    let plan = crate::simulate::plan::plan(&request(a, given), input, writes, &schedule)?;
    if !a.quiet {
        for note in &plan.notes {
            eprintln!("simulate: {note}");
        }
    }
    Ok(plan)
}

/// The bands (up to m, current A) of a study's current schedule.
fn bands(study: &crate::export::spec::amplitude::AmplitudeSpec) -> Vec<(f64, f64)> {
    study
        .schedule
        .iter()
        .map(|b| (b.to_m, b.current_a))
        .collect()
}

/// One device's schedule: its specification's amplitude study's.
fn one_device_schedule(case: &Case, design: &Design) -> Result<Vec<(f64, f64)>, PlanError> {
    let spec = crate::export::build_spec(case, design, "simulate", None)
        .map_err(|e| PlanError::Input(e.to_string()))?;
    Ok(bands(&spec.amplitude))
}

/// A device list's schedule: its specification's study of the element among the others
/// (the list's own MR sizing, as `spec` writes it).
fn list_schedule(entry: &ListEntry) -> Result<Vec<(f64, f64)>, PlanError> {
    let doc =
        crate::export::list::list_doc(&entry.case, entry.case_text(), &entry.result, "simulate");
    let spec = crate::export::spec::list::list_spec(&entry.case, &entry.result, doc, Vec::new());
    let why = || {
        spec.warnings
            .iter()
            .find(|w| w.starts_with("no amplitude study"))
            .cloned()
            .unwrap_or_else(|| "the device list has no MR element to study".into())
    };
    let study = spec
        .amplitude
        .as_ref()
        .ok_or_else(|| PlanError::Input(format!("--control adaptive: {}", why())))?;
    Ok(bands(&study.study))
}
