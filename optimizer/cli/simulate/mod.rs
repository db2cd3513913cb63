//! `cabledamp simulate`: a design in the time domain with its MR element (docs/model.md §12),
//! one or several control laws on the same excitation, in the layout of the dissertation's
//! Table 3-1.

use super::Given;
use super::args::SimulateArgs;
use super::error::CliError;
use super::progress::Progress;
use crate::model::mr::MrModel;
use crate::simulate::{Control, DecayPoint, Excitation, Law, Run, predicted, run as simulate_run};
use rayon::prelude::*;
use std::io::Write;
use std::process::ExitCode;

mod input;
mod plan;
mod render;

use crate::simulate::plan::{Plan, jobs, law_name};
use plan::plan;
use render::render;

/// Runs `simulate`: reads the input, plans every run from the flags (each refused before
/// anything runs), simulates them in parallel and renders the comparison.
pub fn run(a: &SimulateArgs, given: &Given, out: &mut dyn Write) -> Result<ExitCode, CliError> {
    let staged = super::output::staged_out(a.out.as_deref())?;
    let mut plan = plan(a, given, staged.is_some())?;
    let runs = execute(a, &plan)?;
    plan.warnings
        .extend(runs.iter().flat_map(|r| r.warnings.iter().cloned()));
    render(a, out, staged, &plan, &runs)
}

/// Simulates every run of a plan, in parallel; a one-device free decay under a passive law
/// gets the equivalent linearisation's prediction beside its decay.
fn execute(a: &SimulateArgs, plan: &Plan) -> Result<Vec<Run>, CliError> {
    let jobs = jobs(plan);
    if !a.quiet {
        eprintln!(
            "simulate: {} run(s) of {} s, {} Galerkin coordinates",
            jobs.len(),
            a.duration_s,
            plan.prep0.plant.cable.len()
        );
    }
    let progress = Progress::new(jobs.len() as u64, "simulate", a.quiet);
    let element = plan.currents.model.clone().unwrap_or(MrModel::Viscous {
        coef_n_s_per_m: plan.prep0.design_coef,
    });
    let runs: Vec<Run> = jobs
        .par_iter()
        .map(|&(i, k)| {
            let b = &plan.batch[i];
            let c = &b.controls[k];
            let law = Law {
                name: law_name(c, plan.currents.coil),
                control: c.clone(),
                lqg: match c {
                    Control::ClippedLqg { .. } => b.lqg.clone(),
                    Control::Active => b.active.clone(),
                    _ => None,
                },
            };
            let mut r = simulate_run(&b.prep, &b.setup, &law)?;
            r.excitation = b.setup.excitation.key().to_string();
            r.batch = a.batch.then_some(b.point);
            if let (
                Excitation::FreeDecay {
                    mode,
                    amplitude_m,
                    from,
                },
                Control::Passive { current_a },
            ) = (&b.setup.excitation, c)
            {
                let amps: Vec<f64> = r.decay.iter().flatten().map(|p| p.amplitude_m).collect();
                let want = predicted(
                    (&plan.case, &plan.design, plan.list.as_ref()),
                    &b.prep,
                    &element,
                    *current_a,
                    *mode,
                    // A free decay's input is its initial energy (no load works on it).
                    (&amps, Some((*amplitude_m, r.energy_input_j))),
                );
                let points = |zetas: &[Option<f64>]| -> Vec<DecayPoint> {
                    amps.iter()
                        .zip(zetas)
                        .filter_map(|(&a, z)| {
                            z.map(|zeta| DecayPoint {
                                amplitude_m: a,
                                zeta,
                            })
                        })
                        .collect()
                };
                // Released on an orbit that is not the predicted mode's (its energy at the
                // release amplitude another), the prediction describes another motion. On
                // the predicted mode's orbit the ratio is 1.00–1.01 (the shipped TMD-MR
                // beside the anchorage damper, one TMD-MR); two TMDs tuned to mode 1 found
                // another mode's orbit at 0.75, whose decay read 4.4 times the prediction.
                if let (crate::simulate::Release::NonlinearMode, Some(ratio)) =
                    (from, want.start_energy_ratio)
                    && !(0.9..=1.1).contains(&ratio)
                {
                    r.warnings.push(format!(
                        "the decay starts on an orbit with {ratio:.2} times the energy of the predicted mode's at {amplitude_m} m: the release found another mode's orbit (close modes), and the predicted decay does not describe this one"
                    ));
                }
                r.predicted = Some(points(&want.zeta));
                r.predicted_first_harmonic = Some(points(&want.first_harmonic));
                if let Some(end) = want
                    .branch_end_m
                    .filter(|&b| amps.iter().any(|&a| a < b))
                {
                    r.warnings.push(format!(
                        "the predicted decay below {end:.4} m{} is the nearly stuck element's orbit: the damped nonlinear mode followed down from above ends there, and a decay from above keeps sliding at about the damping above it (docs/model.md §11.4), so the prediction there is low",
                        want.lock_up_m
                            .map_or(String::new(), |l| format!(" (down to the lock-up, {l:.4} m)"))
                    ));
                }
            }
            progress.tick();
            Ok(r)
        })
        .collect::<Result<_, crate::simulate::SimError>>()
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    progress.finish();
    Ok(runs)
}
