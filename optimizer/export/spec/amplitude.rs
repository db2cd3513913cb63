//! The amplitude part of a specification: the damping each target mode gets against the
//! cable amplitude with the MR element as it behaves (docs/model.md §11, [`crate::amplitude`]),
//! at every current level and in every tension scenario; where the criterion holds, the
//! lock-up amplitude, and the current that is best in each amplitude band.

use super::Context;
use crate::amplitude::periodic::{self, Method, StudyPoint};
use crate::amplitude::{
    AmplitudePoint, FixedPointStatus, LinearCurve, LinearFamily, ListFamily, PhysicalFamily,
    fixed_point, harmonic_law, linear_curve, locks, may_lock,
};
use crate::case::MrSettings;
use crate::design::PassiveKind;
use crate::export::plots::{Figure, Series, Style};
use crate::model::mr::{CurrentLaw, FirstHarmonic, MrElement, MrModel};
use crate::model::system::System;
use rayon::prelude::*;
use serde::Serialize;

/// Amplitudes of the study (a log grid, and the design amplitude).
pub const AMPLITUDES: usize = 40;
/// The study's largest amplitude, in cable diameters.
pub const TOP_DIAMETERS: f64 = 5.0;
/// The linear curve spans the design's coefficient from 10^−DOWN to 10^UP times (a friction
/// element locks where the coefficient has saturated the mode, well inside the top).
const CURVE_DECADES_DOWN: f64 = 3.0;
const CURVE_DECADES_UP: f64 = 4.0;
/// The default element's current levels, A (its yield force is proportional to the current,
/// the sized yield force at 1 A).
const DEFAULT_CURRENTS_A: [f64; 3] = [0.5, 1.0, 2.0];

/// One point of a curve.
#[derive(Clone, Debug, Serialize)]
pub struct AmplitudeDoc {
    /// Antinode amplitude, m.
    pub amplitude_m: f64,
    /// ζ (None: the fixed point failed).
    pub zeta: Option<f64>,
    /// "converged", "locked", "not-converged" or "not-verified".
    pub status: FixedPointStatus,
    /// C_eq, N·s/m (None where the element locks).
    pub equivalent_n_s_per_m: Option<f64>,
    /// K_eq, N/m.
    pub equivalent_stiffness_n_per_m: f64,
    /// Stroke amplitude, m (the largest stroke over the cycle where the nonlinear mode is
    /// solved).
    pub stroke_m: f64,
    /// How ζ was found: "harmonic-balance" (the damped nonlinear mode), "locked" (below the
    /// exact lock-up amplitude: ζ = 0) or "first-harmonic" (the equivalent linearisation:
    /// a linear element, a bending cable, or where no orbit was found).
    pub method: Method,
    /// The first harmonic's ζ at this amplitude: the fast estimate, beside the model's.
    pub first_harmonic_zeta: Option<f64>,
    /// The largest element force over the orbit's cycle, N (harmonic-balance points).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_force_n: Option<f64>,
    /// The ζ per cycle a free decay through this amplitude's energy reads: the orbit's ζ
    /// corrected for the decay's lag behind its mode (docs/model.md §11.4; harmonic-balance
    /// points with two neighbours on their branch). What a release test measures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decay_zeta: Option<f64>,
}

/// ζ against amplitude for one mode, scenario and current.
#[derive(Clone, Debug, Serialize)]
pub struct AmplitudeCurve {
    /// Scenario index.
    pub scenario: usize,
    /// Its tension factor.
    pub tension_factor: f64,
    /// Cable mode.
    pub mode: usize,
    /// Coil current, A.
    pub current_a: f64,
    /// The exact lock-up amplitude of a friction element in this mode, m: below it the
    /// stuck element carries less than its slip force (None: the element does not lock, or
    /// the nonlinear model does not apply).
    pub lock_up_m: Option<f64>,
    /// Where the orbit followed down from the top ends, m: below it, down to the lock-up,
    /// the points are the nearly stuck element's orbits, at a fraction of the ζ, which a
    /// vibration decaying from above does not follow (it keeps sliding at about the ζ above;
    /// docs/model.md §11.4). None where the curve has one branch.
    pub branch_end_m: Option<f64>,
    /// The points, amplitude increasing.
    pub points: Vec<AmplitudeDoc>,
}

/// What one current level does.
#[derive(Clone, Debug, Serialize)]
pub struct CurrentSummary {
    /// Coil current, A.
    pub current_a: f64,
    /// The element at this current: Bingham's C0 and F_y, or the viscous coefficient.
    pub element: String,
    /// The amplitude ranges [from, to] (m, on the grid) where every target mode meets the
    /// requirement in every scenario.
    pub meets_requirement_m: Vec<[f64; 2]>,
    /// Below this amplitude (m) the element locks in some target mode and scenario: it adds
    /// nothing there (None: it slides over the whole grid).
    pub lock_up_m: Option<f64>,
    /// Below this amplitude (m) a locked state is also a solution in some target mode and
    /// scenario: between `lock_up_m` and this the element slides or sticks depending on the
    /// history (a vibration decaying from above slides, one growing from rest may stick).
    pub may_lock_below_m: Option<f64>,
    /// The highest amplitude (m) where, in some target mode and scenario, the orbit followed
    /// down from the top ends ([`AmplitudeCurve::branch_end_m`]): from there down to the
    /// lock-up the study's ζ under-states a decay from above (None: nowhere).
    pub branch_end_m: Option<f64>,
    /// The weakest ζ over target modes and scenarios at the design amplitude.
    pub weakest_zeta_at_design: Option<f64>,
}

/// One band of the amplitude-adaptive schedule.
#[derive(Clone, Debug, Serialize)]
pub struct Band {
    /// From, m (grid amplitude).
    pub from_m: f64,
    /// To, m.
    pub to_m: f64,
    /// The current that gives the best weakest ζ here, A.
    pub current_a: f64,
    /// That weakest ζ at the band's ends.
    pub weakest_zeta: [f64; 2],
}

/// The amplitude study.
#[derive(Clone, Debug, Serialize)]
pub struct AmplitudeSpec {
    /// "viscous", "bingham" or "bouc-wen".
    pub model: &'static str,
    /// Where the element comes from.
    pub source: String,
    /// The method, in a sentence.
    pub method: &'static str,
    /// The design amplitude, m.
    pub design_amplitude_m: f64,
    /// The required ζ, if any.
    pub required_zeta: Option<f64>,
    /// Per current level.
    pub per_current: Vec<CurrentSummary>,
    /// The amplitude-adaptive schedule: the best current per band.
    pub schedule: Vec<Band>,
    /// The amplitude ranges where the schedule meets the requirement.
    pub schedule_meets_requirement_m: Vec<[f64; 2]>,
    /// Points whose fixed point failed (not converged or not verified).
    pub failures: usize,
    /// Every curve.
    /// The smallest antinode amplitude at which some mode, current or scenario moves the
    /// element faster or further than the test records it was fitted to (the case's
    /// `[mr] fitted_*`), m: above it the study extrapolates the law. Absent without them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extrapolates_from_m: Option<f64>,
    pub curves: Vec<AmplitudeCurve>,
}

impl AmplitudeSpec {
    /// The point at the design amplitude of mode `mode` in scenario `scenario` at `current_a`.
    pub fn at_design(&self, scenario: usize, mode: usize, current_a: f64) -> Option<&AmplitudeDoc> {
        self.curves
            .iter()
            .find(|c| c.scenario == scenario && c.mode == mode && c.current_a == current_a)?
            .points
            .iter()
            .find(|p| p.amplitude_m == self.design_amplitude_m)
    }

    /// The warning that the sized element sticks at the design amplitude of mode `mode` in
    /// scenario `scenario` at its sized current: the first harmonic's sizing gives it the
    /// design's dashpot there, but the stuck state holds below the exact lock-up amplitude
    /// (a tuned inerter's element at an anchorage, whose stuck force is the inertance's,
    /// locks so), and stuck it adds nothing.
    pub(super) fn sized_locked_warning(&self, scenario: usize, mode: usize) -> Option<String> {
        let curve = self
            .curves
            .iter()
            .find(|c| c.scenario == scenario && c.mode == mode && c.current_a == SIZED_CURRENT_A)?;
        let point = self.at_design(scenario, mode, SIZED_CURRENT_A)?;
        (point.method == crate::amplitude::periodic::Method::Locked).then(|| {
            format!(
                "the sized MR element can stick at the design amplitude ({} m, mode {mode}, tension × {}, {SIZED_CURRENT_A} A): a vibration growing from rest finds it stuck up to {} m, where the stuck element carries less than its yield force, and stuck it adds no damping of its own (a decay from above slides), although its first harmonic was sized to the design's dashpot there; a lower current or a smaller yield force lets it slide",
                self.design_amplitude_m,
                curve.tension_factor,
                curve
                    .lock_up_m
                    .map_or("its lock-up amplitude".into(), |l| format!("{l:.4}"))
            )
        })
    }

    /// The sized element at its sized current at the design amplitude of mode `mode` in
    /// scenario `scenario` (the specification's `mr … at_design`).
    pub(super) fn sized_at_design(
        &self,
        scenario: usize,
        mode: usize,
    ) -> Option<crate::export::result::MrAtDesign> {
        self.at_design(scenario, mode, SIZED_CURRENT_A)
            .map(|p| crate::export::result::MrAtDesign {
                zeta: p.zeta,
                stroke_m: p.stroke_m,
                peak_force_n: p.peak_force_n,
                method: p.method,
            })
    }
}

/// The current at which the sized element (no `[mr]` section) has the sized yield force, A.
pub(super) const SIZED_CURRENT_A: f64 = 1.0;

/// The method, as the report states it.
const METHOD: &str = "a Bingham element with friction or a Bouc–Wen element: the damped nonlinear mode (docs/model.md §11.4), harmonic balance over 8 odd harmonics on the time domain's modal cable (30 sines and the device's static shape), the element the time domain's slider or Spencer's model in its steady cycle on the orbit's stroke; below a friction element's exact lock-up amplitude it is stuck and adds nothing (ζ = 0). A viscous element, a bending cable, or an amplitude where no orbit is found: equivalent linearisation (docs/model.md §11), the fixed point C = C_eq(X, ω) of the element's first harmonic on a verified root-finder curve, labelled first-harmonic. first_harmonic_zeta gives the equivalent linearisation beside every point; decay_zeta, where given, the ζ per cycle a free decay through the point's energy reads (the orbit's corrected to first order for the decay's lag behind its mode, docs/model.md §11.4)";

/// The element of the study: the case's `[mr]`, else the sized Bingham element.
fn element(ctx: &Context, sized_yield_n: Option<f64>) -> (MrSettings, String) {
    let design_coef = ctx.built(ctx.nominal).damping_n_s_per_m;
    match &ctx.case.file.mr {
        Some(MrSettings {
            model: None,
            currents_a,
            ..
        }) => (
            MrSettings {
                model: Some(MrModel::Viscous {
                    coef_n_s_per_m: design_coef,
                }),
                currents_a: currents_a.clone(),
                fitted: None,
            },
            "case [mr]: viscous, the design's coefficient".into(),
        ),
        Some(s) => (s.clone(), "case [mr]".into()),
        None => (
            MrSettings {
                model: Some(MrModel::Bingham {
                    c0: CurrentLaw::Fixed(ctx.case.file.spec.mr_passive_n_s_per_m),
                    yield_force: CurrentLaw::Affine {
                        at_zero: 0.0,
                        per_a: sized_yield_n.unwrap_or(0.0) / SIZED_CURRENT_A,
                    },
                }),
                currents_a: DEFAULT_CURRENTS_A.to_vec(),
                fitted: None,
            },
            "the sized Bingham element below (no [mr] section): C0 as given, F_y proportional to the current, the sized F_y at 1 A".into(),
        ),
    }
}

fn describe(e: &MrElement) -> String {
    match e {
        MrElement::Viscous { coef } => format!("C = {coef:.4} N·s/m"),
        MrElement::Bingham { c0, yield_force } => {
            format!("C0 = {c0:.4} N·s/m, F_y = {yield_force:.4} N")
        }
        MrElement::BoucWen { command_v, params } => {
            format!("Bouc–Wen, command {command_v:.3} {}", params.command_unit)
        }
    }
}

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// The study's antinode amplitudes, m: a log grid from 1 mm (or a tenth of the design
/// amplitude) to [`TOP_DIAMETERS`] cable diameters (or twice the design amplitude), the design
/// amplitude among them.
fn study_amplitudes(design_amplitude: f64, diameter: f64) -> Vec<f64> {
    let lo = 1e-3f64.min(design_amplitude / 10.0);
    let hi = (TOP_DIAMETERS * diameter).max(2.0 * design_amplitude);
    let mut amplitudes = log_grid(lo, hi, AMPLITUDES);
    if !amplitudes.contains(&design_amplitude) {
        amplitudes.push(design_amplitude);
        amplitudes.sort_by(f64::total_cmp);
    }
    amplitudes
}

/// A device list's part of the study: the element's device (the one-device `ctx` of the
/// study) among the list's other devices as designed ([`crate::design::list_element`]).
pub(super) struct ListPart {
    /// The design's system in each scenario (the element's device at its design).
    pub systems: Vec<System>,
    /// The element's device's index in the list.
    pub element: usize,
    /// The other devices, linear, in physical units: (ξ, device).
    pub beside: Vec<(f64, PassiveKind)>,
}

/// The amplitude study of the design (`sized_yield_n`: the specification's sized F_y); of a
/// device list's element device among the others where `list` is given.
pub(super) fn amplitude(
    ctx: &Context,
    design_amplitude: f64,
    target_modes: &[usize],
    sized_yield_n: Option<f64>,
    (nonlinear, list): (bool, Option<&ListPart>),
) -> AmplitudeSpec {
    let (settings, source) = element(ctx, sized_yield_n);
    let model = settings.model.expect("the study's element is set");
    let amplitudes = study_amplitudes(design_amplitude, ctx.cable.diameter_m);
    let design_coef = ctx.built(ctx.nominal).damping_n_s_per_m.max(1e-6);
    let families: Vec<Box<dyn LinearFamily>> =
        (0..ctx.scens.len()).map(|s| family(ctx, s, list)).collect();
    let jobs: Vec<(usize, usize)> = (0..families.len())
        .flat_map(|s| target_modes.iter().map(move |&m| (s, m)))
        .collect();
    let curves: Vec<LinearCurve> = jobs
        .par_iter()
        .map(|&(s, m)| {
            linear_curve(
                families[s].as_ref(),
                m,
                design_coef * 10f64.powf(-CURVE_DECADES_DOWN),
                design_coef * 10f64.powf(CURVE_DECADES_UP),
            )
        })
        .collect();
    let elements: Vec<MrElement> = settings.currents_a.iter().map(|&i| model.at(i)).collect();
    // A Bouc–Wen element's first harmonic tabulated once per current and mode, over the
    // strokes and frequencies that mode's curves visit in every scenario (closed forms as
    // they are); law[c][j] serves job j.
    let tabulate = |e: &MrElement, mode: usize| {
        let visited: Vec<(&dyn LinearFamily, &LinearCurve)> = jobs
            .iter()
            .zip(&curves)
            .filter(|((_, m), _)| *m == mode)
            .map(|(&(s, _), c)| (families[s].as_ref(), c))
            .collect();
        harmonic_law(e, &visited, &amplitudes)
    };
    let laws: Vec<Vec<std::sync::Arc<dyn FirstHarmonic>>> = elements
        .iter()
        .map(|e| {
            let per_mode: Vec<(usize, std::sync::Arc<dyn FirstHarmonic>)> = target_modes
                .iter()
                .map(|&m| (m, std::sync::Arc::from(tabulate(e, m))))
                .collect();
            jobs.iter()
                .map(|&(_, m)| {
                    per_mode
                        .iter()
                        .find(|(pm, _)| *pm == m)
                        .map(|(_, law)| law.clone())
                        .expect("every job's mode is a target mode")
                })
                .collect()
        })
        .collect();
    // Every (current, job, amplitude) fixed point in one parallel pass, in order.
    let tasks: Vec<(usize, usize)> = (0..settings.currents_a.len())
        .flat_map(|c| (0..jobs.len()).map(move |j| (c, j)))
        .collect();
    let fitted = settings.fitted;
    let (linears, sliders) = nonlinear_parts(ctx, &elements, (nonlinear, list));
    let solved: Vec<(AmplitudeCurve, Option<f64>, Option<f64>)> = tasks
        .par_iter()
        .map(|&(c, j)| {
            let (s, m) = jobs[j];
            let first: Vec<AmplitudePoint> = amplitudes
                .par_iter()
                .map(|&a| fixed_point(families[s].as_ref(), &curves[j], laws[c][j].as_ref(), a))
                .collect();
            let along = match (&linears[s], sliders[c]) {
                (Some(lin), Some(law)) => periodic::along(lin, &law, &first),
                _ => periodic::Along::first_harmonic(&first),
            };
            let (points, lock) = (&along.points, along.lock_up_m);
            let plain: Vec<AmplitudePoint> = points.iter().map(|p| p.point).collect();
            let beyond = fitted.and_then(|f| first_beyond(&plain, f));
            let curve = AmplitudeCurve {
                scenario: s,
                tension_factor: ctx.scens[s].factor,
                mode: m,
                current_a: settings.currents_a[c],
                lock_up_m: lock,
                branch_end_m: along.branch_end_m(),
                points: points.iter().map(doc).collect(),
            };
            (curve, beyond, lock)
        })
        .collect();
    let locks: Vec<(f64, Option<f64>)> = solved.iter().map(|(k, _, l)| (k.current_a, *l)).collect();
    let (out_curves, beyond): (Vec<AmplitudeCurve>, Vec<Option<f64>>) =
        solved.into_iter().map(|(k, b, _)| (k, b)).unzip();
    let extrapolates_from_m = beyond.into_iter().flatten().reduce(f64::min);
    let required = ctx.case.file.requirement.map(|r| r.zeta);
    let per_level = weakest_per_level(&out_curves, &settings.currents_a, amplitudes.len());
    let design_index = amplitudes
        .iter()
        .position(|&a| a == design_amplitude)
        .expect("the grid holds the design amplitude");
    let study = Study {
        amplitudes: &amplitudes,
        families: &families,
        jobs: &jobs,
        curves: &curves,
        curves_out: &out_curves,
    };
    let per_current = settings
        .currents_a
        .iter()
        .enumerate()
        .map(|(c, &current)| {
            let exact = locks
                .iter()
                .filter(|(i, l)| *i == current && l.is_some())
                .filter_map(|(_, l)| *l)
                .reduce(f64::max);
            study.summary(
                current,
                (&elements[c], &laws[c], exact),
                (&per_level[c], required),
                design_index,
            )
        })
        .collect();
    let (schedule, best) = schedule(&amplitudes, &settings.currents_a, &per_level);
    let failures = out_curves
        .iter()
        .flat_map(|k| &k.points)
        .filter(|p| !ok(p.status))
        .count();
    AmplitudeSpec {
        model: model.key(),
        source,
        method: METHOD,
        design_amplitude_m: design_amplitude,
        required_zeta: required,
        per_current,
        schedule_meets_requirement_m: ranges(&amplitudes, &best, required),
        schedule,
        failures,
        extrapolates_from_m,
        curves: out_curves,
    }
}

/// The nonlinear study's pieces: each scenario's modal cable and each current's law (a
/// slider with F_ref the study's largest yield force and δ the time domain's pre-yield
/// displacement, or the Bouc–Wen element); None where the first harmonic stays (`nonlinear`
/// false, a linear element, a bending cable).
fn nonlinear_parts(
    ctx: &Context,
    elements: &[MrElement],
    (nonlinear, list): (bool, Option<&ListPart>),
) -> (Vec<Option<periodic::Linear>>, Vec<Option<periodic::Law>>) {
    let linears = (0..ctx.scens.len())
        .map(|s| modal_linear(ctx, s, list))
        .collect();
    let top_yield = elements
        .iter()
        .map(|e| match e {
            MrElement::Bingham { yield_force, .. } => *yield_force,
            _ => 0.0,
        })
        .fold(0.0, f64::max);
    let pre_yield_m = crate::simulate::defaults::pre_yield_m(&ctx.cable);
    let sliders = elements
        .iter()
        .map(|e| nonlinear_law(e, top_yield, pre_yield_m).filter(|_| nonlinear))
        .collect();
    (linears, sliders)
}

/// The weakest ζ over target modes and scenarios per current and amplitude (None where a
/// point has no figure).
fn weakest_per_level(
    curves: &[AmplitudeCurve],
    currents: &[f64],
    amplitudes: usize,
) -> Vec<Vec<Option<f64>>> {
    currents
        .iter()
        .map(|&current| {
            (0..amplitudes)
                .map(|i| {
                    curves
                        .iter()
                        .filter(|k| k.current_a == current)
                        .map(|k| k.points[i].zeta.filter(|_| ok(k.points[i].status)))
                        .try_fold(f64::INFINITY, |acc, z| z.map(|z| acc.min(z)))
                })
                .collect()
        })
        .collect()
}

/// The first amplitude at which the element moves faster or further than the motion `f` it
/// was fitted to.
fn first_beyond(points: &[AmplitudePoint], f: crate::case::FittedMotion) -> Option<f64> {
    points
        .iter()
        .find(|p| {
            ok(p.status)
                && (p.stroke_m * p.omega_rad_s > f.max_velocity_m_s || p.stroke_m > f.max_stroke_m)
        })
        .map(|p| p.amplitude_m)
}

/// The pieces of the amplitude study every current shares.
struct Study<'a> {
    amplitudes: &'a [f64],
    families: &'a [Box<dyn LinearFamily>],
    /// (scenario, mode) of each curve.
    jobs: &'a [(usize, usize)],
    curves: &'a [LinearCurve],
    curves_out: &'a [AmplitudeCurve],
}

impl Study<'_> {
    /// One current's summary: where the weakest mode meets the requirement (`weakest`: its ζ
    /// per amplitude, and the requirement), where the element locks up and where it may lock
    /// (the exact lock-up amplitude, the largest over modes and scenarios, where the nonlinear
    /// model applies; else the first harmonic's, bisected between the grid's amplitudes), where
    /// the orbit followed from above ends, and the weakest ζ at the design amplitude.
    fn summary(
        &self,
        current: f64,
        (element, laws, exact): (
            &MrElement,
            &[std::sync::Arc<dyn FirstHarmonic>],
            Option<f64>,
        ),
        (weakest, required): (&[Option<f64>], Option<f64>),
        design_index: usize,
    ) -> CurrentSummary {
        let branch_end_m = self
            .curves_out
            .iter()
            .filter(|k| k.current_a == current)
            .filter_map(|k| k.branch_end_m)
            .reduce(f64::max);
        if let Some(lock) = exact {
            return CurrentSummary {
                current_a: current,
                element: describe(element),
                meets_requirement_m: ranges(self.amplitudes, weakest, required),
                lock_up_m: Some(lock),
                may_lock_below_m: Some(lock),
                branch_end_m,
                weakest_zeta_at_design: weakest[design_index],
            };
        }
        let amplitudes = self.amplitudes;
        let locked_at = (0..amplitudes.len()).rev().find(|&i| {
            self.curves_out
                .iter()
                .filter(|k| k.current_a == current)
                .any(|k| k.points[i].status == FixedPointStatus::Locked)
        });
        let edge = |test: &dyn Fn(f64) -> bool| {
            let below = (0..amplitudes.len()).rev().find(|&i| test(amplitudes[i]))?;
            Some(bisect_edge(
                test,
                amplitudes[below],
                amplitudes.get(below + 1).copied(),
            ))
        };
        let may_lock_below_m = edge(&|a: f64| {
            self.jobs.iter().enumerate().any(|(j, &(s, _))| {
                may_lock(
                    self.families[s].as_ref(),
                    &self.curves[j],
                    laws[j].as_ref(),
                    a,
                )
            })
        });
        CurrentSummary {
            current_a: current,
            element: describe(element),
            meets_requirement_m: ranges(amplitudes, weakest, required),
            lock_up_m: locked_at.map(|i| {
                let any_locked = |a: f64| {
                    self.jobs.iter().enumerate().any(|(j, &(s, _))| {
                        locks(
                            self.families[s].as_ref(),
                            &self.curves[j],
                            laws[j].as_ref(),
                            a,
                        )
                    })
                };
                bisect_edge(&any_locked, amplitudes[i], amplitudes.get(i + 1).copied())
            }),
            may_lock_below_m,
            branch_end_m,
            weakest_zeta_at_design: weakest[design_index],
        }
    }
}

fn ok(s: FixedPointStatus) -> bool {
    matches!(s, FixedPointStatus::Converged | FixedPointStatus::Locked)
}

fn doc(sp: &StudyPoint) -> AmplitudeDoc {
    let p = &sp.point;
    AmplitudeDoc {
        amplitude_m: p.amplitude_m,
        zeta: p.zeta,
        status: p.status,
        equivalent_n_s_per_m: (sp.method == Method::FirstHarmonic
            && p.status != FixedPointStatus::Locked)
            .then_some(p.coef_n_s_per_m),
        equivalent_stiffness_n_per_m: p.stiffness_n_per_m,
        stroke_m: p.stroke_m,
        method: sp.method,
        first_harmonic_zeta: sp.first_harmonic_zeta,
        peak_force_n: sp.peak_force_n,
        decay_zeta: sp.decay_zeta,
    }
}

/// Galerkin sines of the nonlinear study's modal cable (the device's static shape beside).
const STUDY_SINES: usize = 30;

/// The modal cable of scenario `s` with the design's device (and a device list's others
/// beside it, their static shapes in the basis), for the nonlinear study; None for a bending
/// cable (the modal model is the string's, as in the time domain) or an inextensible one
/// (λ² = ∞: the modal model needs a finite sag stiffness).
fn modal_linear(ctx: &Context, s: usize, list: Option<&ListPart>) -> Option<periodic::Linear> {
    let sc = &ctx.scens[s];
    if sc.bending.is_some() || !sc.lambda2.is_finite() {
        return None;
    }
    let built = ctx.built(s);
    let beside = list.map_or(&[][..], |l| &l.beside[..]);
    let mut points = vec![ctx.design.position];
    points.extend(beside.iter().map(|(xi, _)| *xi));
    points.sort_by(f64::total_cmp);
    let cable = crate::model::modal_cable::CableTd::new(
        ctx.cable.length_m,
        ctx.cable.mass_per_m,
        ctx.cable.tension_n * sc.factor,
        sc.lambda2,
        STUDY_SINES,
        &points,
    );
    let linear = periodic::Linear::new(
        &cable,
        ctx.design.position,
        0.0,
        built.mass_kg.zip(built.stiffness_n_per_m),
    );
    if beside.is_empty() {
        return Some(linear);
    }
    Some(linear.with_beside(&cable, beside))
}

/// The element as the nonlinear mode sees it: a Bingham element with friction as the time
/// domain's slider (F_ref the study's largest yield force, δ the time domain's pre-yield
/// displacement), a Bouc–Wen element as it is. None for a linear element.
fn nonlinear_law(e: &MrElement, top_yield_n: f64, pre_yield_m: f64) -> Option<periodic::Law> {
    match *e {
        MrElement::BoucWen { params, command_v } => {
            Some(periodic::Law::BoucWen { params, command_v })
        }
        MrElement::Bingham { c0, yield_force } if yield_force > 0.0 && top_yield_n > 0.0 => {
            Some(periodic::Law::Slider {
                c0,
                reference_yield_n: top_yield_n,
                ratio: yield_force / top_yield_n,
                pre_yield_m,
            })
        }
        _ => None,
    }
}

/// The linear family of scenario `s`: the design's device alone, or among a device list's
/// others.
fn family(ctx: &Context, s: usize, list: Option<&ListPart>) -> Box<dyn LinearFamily> {
    let element = physical_family(ctx, s);
    match list {
        None => Box::new(element),
        Some(l) => Box::new(ListFamily {
            element,
            system: l.systems[s].clone(),
            index: l.element,
        }),
    }
}

fn physical_family(ctx: &Context, s: usize) -> PhysicalFamily {
    let built = ctx.built(s);
    let sc = &ctx.scens[s];
    PhysicalFamily {
        model: sc.model(),
        position: ctx.design.position,
        mass_per_m: ctx.cable.mass_per_m,
        length_m: ctx.cable.length_m,
        tension_n: ctx.cable.tension_n * sc.factor,
        omega0: ctx.omega0(s),
        tmd: built.mass_kg.zip(built.stiffness_n_per_m),
        modes: ctx.case.file.modes,
    }
}

/// The contiguous grid ranges where the weakest ζ meets `required`.
fn ranges(amplitudes: &[f64], weakest: &[Option<f64>], required: Option<f64>) -> Vec<[f64; 2]> {
    let Some(req) = required else {
        return Vec::new();
    };
    let mut out: Vec<[f64; 2]> = Vec::new();
    let mut open: Option<f64> = None;
    for (i, &a) in amplitudes.iter().enumerate() {
        let meets = weakest[i].is_some_and(|z| z >= req);
        match (meets, open) {
            (true, None) => open = Some(a),
            (false, Some(from)) => {
                out.push([from, amplitudes[i - 1]]);
                open = None;
            }
            _ => {}
        }
    }
    if let Some(from) = open {
        out.push([from, amplitudes[amplitudes.len() - 1]]);
    }
    out
}

/// The amplitude between `inside` (where `test` holds) and `outside` (where it does not),
/// by bisection in ln A.
fn bisect_edge(test: &dyn Fn(f64) -> bool, inside: f64, outside: Option<f64>) -> f64 {
    let Some(outside) = outside else {
        return inside;
    };
    crate::numerics::edge(test, inside, outside, 20, true).1
}

/// The best current per amplitude, grouped into bands, and the weakest ζ it gives.
fn schedule(
    amplitudes: &[f64],
    currents: &[f64],
    per_level: &[Vec<Option<f64>>],
) -> (Vec<Band>, Vec<Option<f64>>) {
    let mut bands: Vec<Band> = Vec::new();
    let mut best_zeta = Vec::with_capacity(amplitudes.len());
    for (i, &a) in amplitudes.iter().enumerate() {
        let best = (0..currents.len())
            .filter_map(|c| per_level[c][i].map(|z| (c, z)))
            .max_by(|x, y| x.1.total_cmp(&y.1));
        best_zeta.push(best.map(|b| b.1));
        let Some((c, z)) = best else {
            continue;
        };
        match bands.last_mut() {
            Some(b) if b.current_a == currents[c] && i > 0 && b.to_m == amplitudes[i - 1] => {
                b.to_m = a;
                b.weakest_zeta[1] = z;
            }
            _ => bands.push(Band {
                from_m: a,
                to_m: a,
                current_a: currents[c],
                weakest_zeta: [z, z],
            }),
        }
    }
    (bands, best_zeta)
}

/// ζ against amplitude: the weakest target mode over the scenarios, one curve per current,
/// with the requirement and the design amplitude.
pub fn figure(a: &AmplitudeSpec) -> Figure {
    let mut fig = Figure::new(
        format!("Damping against cable amplitude ({} element)", a.model),
        "antinode amplitude (m)",
        "weakest target-mode ζ (%)",
    );
    fig.log_x = true;
    let mut currents: Vec<f64> = a.curves.iter().map(|c| c.current_a).collect();
    currents.dedup();
    let mut top: f64 = 0.0;
    for &current in &currents {
        let mine: Vec<&AmplitudeCurve> =
            a.curves.iter().filter(|c| c.current_a == current).collect();
        let Some(first) = mine.first() else { continue };
        let points: Vec<(f64, f64)> = (0..first.points.len())
            .filter_map(|i| {
                let z = mine
                    .iter()
                    .map(|c| c.points[i].zeta.filter(|_| ok(c.points[i].status)))
                    .try_fold(f64::INFINITY, |acc, z| z.map(|z| acc.min(z)))?;
                Some((first.points[i].amplitude_m, 100.0 * z))
            })
            .collect();
        top = points.iter().map(|p| p.1).fold(top, f64::max);
        fig.series
            .push(Series::new(format!("{current} A"), points, Style::Line));
    }
    let xs: Vec<f64> = a
        .curves
        .first()
        .map(|c| c.points.iter().map(|p| p.amplitude_m).collect())
        .unwrap_or_default();
    if let (Some(req), Some(&x0), Some(&x1)) = (a.required_zeta, xs.first(), xs.last()) {
        fig.series.push(Series::new(
            "requirement",
            vec![(x0, 100.0 * req), (x1, 100.0 * req)],
            Style::Dashed,
        ));
        top = top.max(100.0 * req);
    }
    fig.series.push(Series::new(
        "design amplitude",
        vec![
            (a.design_amplitude_m, 0.0),
            (a.design_amplitude_m, top * 1.05),
        ],
        Style::Dashed,
    ));
    fig
}
