//! Universal design charts: the best damping a TMD-MR can give a cable mode, over a grid of
//! mass ratio × position for each λ², and the viscous damper's exact universal curve.
//!
//! TMD: for each target mode n and λ², one sweep over (r1, μ, ν, η) on the chosen backend
//! ranks every point by the max-min of cable mode n and the damper mode (the rule `run` uses
//! for a tuned mode); each (r1, μ) cell's best (ν, η) is refined with the trust-region stage
//! of `run` (ν and η free, the case's own objective) and re-solved with the verified root
//! finder. The chart's value is the better of the refined and the grid optimum, both
//! verified.
//!
//! Viscous: ζ_n/r1 against κ = 2π²·n·r1·ξ_v from a sweep over (λ², ξ_v) per (r1, n), and
//! each curve's optimum refined by a golden-section search on the verified solver; the
//! optimum's ζ_n/r1 against λ² on a finer λ² list.

use crate::case::VarName;
use crate::model::network::Network;
use crate::model::system::System;
use crate::model::{CableModel, Closed, ClosedKind, Device, Ends, Objective, bare_modes};
use crate::numerics::golden_section_max;
use crate::refine::problem::{Coordinates, scenarios};
use crate::refine::trust_region::{Quiet, refine};
use crate::roots::solve_modes;
use crate::sweep::grid::{
    SLOT_DAMPING, SLOT_FREQ_RATIO, SLOT_LAMBDA2, SLOT_MASS_RATIO, SLOT_POSITION,
};
use crate::sweep::point::STATUS_OK;
use crate::sweep::{
    AxisSpec, FieldPoint, Grid, Sampling, Silent, SweepBackend, SweepJob, run_sweep,
};
use rayon::prelude::*;
use std::f64::consts::PI;

/// What a chart run covers.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartSettings {
    /// Target cable modes.
    pub modes: Vec<usize>,
    /// λ² values.
    pub lambda2: Vec<f64>,
    /// Mass ratios μ of the TMD grid.
    pub mass_ratios: Vec<f64>,
    /// Positions r1 of the TMD grid.
    pub positions: Vec<f64>,
    /// ν values per cell, as fractions of the bare frequency of the target mode.
    pub tuning: AxisSpec,
    /// η values per cell.
    pub damping: AxisSpec,
    /// Positions of the viscous curves.
    pub viscous_positions: Vec<f64>,
    /// κ values of the viscous curves.
    pub kappa: AxisSpec,
    /// λ² values of the viscous optimum against λ².
    pub optimum_lambda2: Vec<f64>,
    /// Bending stiffness (ξ, ends): every chart is then a tensioned beam's (λ² = 0 only).
    pub bending: Option<(f64, Ends)>,
    /// The viscous damper's support stiffness k̄_s = k·L/T in series (none: rigid). The
    /// sweep kernels do not model it: its curves are solved point by point on the CPU.
    pub support: Option<f64>,
}

/// Grid values per TMD axis at resolution 1 ([`ChartSettings::new`] scales them).
pub const BASE_MASS_RATIOS: usize = 10;
/// See [`BASE_MASS_RATIOS`].
pub const BASE_POSITIONS: usize = 13;
/// (ν, η) values per cell at resolution 1, each.
pub const BASE_CELL_AXIS: usize = 18;
/// The TMD chart's mass ratios run from …
pub const MASS_RATIO_RANGE: (f64, f64) = (0.002, 0.1);
/// … and its positions.
pub const POSITION_RANGE: (f64, f64) = (0.02, 0.5);
/// ν of a cell, relative to the target mode's bare frequency.
pub const TUNING_RANGE: (f64, f64) = (0.55, 1.15);
/// η of a cell (log).
pub const DAMPING_RANGE: (f64, f64) = (5e-4, 0.8);
/// Positions of the viscous curves.
pub const VISCOUS_POSITIONS: [f64; 4] = [0.01, 0.02, 0.05, 0.1];
/// κ range of the viscous curves (log).
pub const KAPPA_RANGE: (f64, f64) = (0.01, 100.0);
/// A cell with |sin(nπr1)| below this is near a node of mode n: its refinement also starts
/// from each quadrant's best grid point.
pub const NEAR_NODE: f64 = 0.5;
/// Golden-section steps of a viscous optimum (the bracket shrinks by 0.618 each).
pub const GOLDEN_STEPS: usize = 40;

impl ChartSettings {
    /// The charts of `modes` and `lambda2` at `resolution` (1 the default; each axis's
    /// count scales with it).
    pub fn new(modes: Vec<usize>, lambda2: Vec<f64>, resolution: f64) -> Self {
        let n = |base: usize| ((base as f64 * resolution).round() as usize).max(2);
        let lin = |(a, b): (f64, f64), count: usize| -> Vec<f64> {
            (0..count)
                .map(|i| a + (b - a) * i as f64 / (count - 1) as f64)
                .collect()
        };
        let log = |(a, b): (f64, f64), count: usize| -> Vec<f64> {
            (0..count)
                .map(|i| a * (b / a).powf(i as f64 / (count - 1) as f64))
                .collect()
        };
        let mut optimum_lambda2 = lin((0.0, 60.0), n(25));
        optimum_lambda2.push(4.0 * PI * PI);
        optimum_lambda2.sort_by(f64::total_cmp);
        Self {
            modes,
            lambda2,
            mass_ratios: log(MASS_RATIO_RANGE, n(BASE_MASS_RATIOS)),
            positions: lin(POSITION_RANGE, n(BASE_POSITIONS)),
            tuning: AxisSpec::Linear {
                from: TUNING_RANGE.0,
                to: TUNING_RANGE.1,
                count: n(BASE_CELL_AXIS),
            },
            damping: AxisSpec::Log {
                from: DAMPING_RANGE.0,
                to: DAMPING_RANGE.1,
                count: n(BASE_CELL_AXIS),
            },
            viscous_positions: VISCOUS_POSITIONS.to_vec(),
            kappa: AxisSpec::Log {
                from: KAPPA_RANGE.0,
                to: KAPPA_RANGE.1,
                count: n(49),
            },
            optimum_lambda2,
            bending: None,
            support: None,
        }
    }

    /// The cable model of a charted λ².
    pub fn model(&self, lambda2: f64) -> CableModel<f64> {
        model_of(lambda2, self.bending)
    }

    /// TMD cells (and sweep points) the settings make.
    pub fn tmd_cells(&self) -> u64 {
        (self.modes.len() * self.lambda2.len() * self.mass_ratios.len() * self.positions.len())
            as u64
    }

    /// Sweep points of the TMD charts.
    pub fn tmd_points(&self) -> u64 {
        self.tmd_cells() * (self.tuning.count() * self.damping.count()) as u64
    }
}

/// One TMD chart grid point, refined.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TmdCell {
    /// Target cable mode n.
    pub mode: usize,
    /// λ².
    pub lambda2: f64,
    /// μ.
    pub mass_ratio: f64,
    /// r1.
    pub position: f64,
    /// The best attainable ζ: min(ζ of cable mode n, ζ of the damper mode), verified.
    pub zeta: f64,
    /// ν at the optimum.
    pub freq_ratio: f64,
    /// η at the optimum.
    pub damping_ratio: f64,
    /// ζ of cable mode n at the optimum.
    pub zeta_cable: f64,
    /// ζ of the damper mode at the optimum.
    pub zeta_damper: f64,
    /// The grid's best ζ (the backend's, before refinement).
    pub grid_zeta: f64,
    /// Whether the refinement improved on the grid point.
    pub refined: bool,
    /// Whether the argument principle proved the optimum's root count.
    pub verified: bool,
}

/// One point of a viscous universal curve.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ViscousPoint {
    /// Cable mode n.
    pub mode: usize,
    /// λ².
    pub lambda2: f64,
    /// r1.
    pub position: f64,
    /// κ = 2π²·n·r1·ξ_v.
    pub kappa: f64,
    /// ζ_n (the backend's).
    pub zeta: f64,
}

/// A viscous curve's optimum over ξ_v, refined and verified.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ViscousOptimum {
    /// Cable mode n.
    pub mode: usize,
    /// λ².
    pub lambda2: f64,
    /// r1.
    pub position: f64,
    /// κ at the optimum.
    pub kappa: f64,
    /// ζ_n at the optimum.
    pub zeta: f64,
    /// Whether the argument principle proved the root count there.
    pub verified: bool,
}

/// Everything a chart run computes.
#[derive(Clone, Debug, PartialEq)]
pub struct Charts {
    /// The TMD cells, by mode, λ², position, μ.
    pub tmd: Vec<TmdCell>,
    /// The viscous curves, by mode, position, λ², κ.
    pub viscous: Vec<ViscousPoint>,
    /// Each viscous curve's optimum (the charted λ² list and the finer optimum list).
    pub viscous_optima: Vec<ViscousOptimum>,
    /// Sweep points evaluated on the backend.
    pub points: u64,
    /// Designs refined (TMD cells and viscous optima).
    pub refined: u64,
    /// Seconds in the sweeps.
    pub sweep_seconds: f64,
    /// Seconds in the refinement.
    pub refine_seconds: f64,
}

/// Progress of a chart run.
pub trait ChartObserver: Sync {
    /// A stage starts with `total` units.
    fn stage(&self, _name: &str, _total: u64) {}
    /// `n` more units done.
    fn advance(&self, _n: u64) {}
}

/// Ignores progress.
pub struct NoProgress;
impl ChartObserver for NoProgress {}

/// The cable model of λ², or of the tensioned beam (ξ, ends) (λ² = 0).
pub fn model_of(lambda2: f64, bending: Option<(f64, Ends)>) -> CableModel<f64> {
    match bending {
        Some((xi, ends)) => CableModel::Beam { xi, ends },
        None => CableModel::from_lambda2(lambda2),
    }
}

/// The bare frequency (|S|) of mode n.
fn bare_frequency(model: &CableModel<f64>, n: usize) -> f64 {
    bare_modes(model, n)[n - 1].freq
}

/// The nondimensional case of one TMD cell: μ and r1 fixed, ν and η free over the cell's
/// ranges, max-min of mode n and the damper mode.
pub fn cell_case_text(
    mode: usize,
    lambda2: f64,
    bending: Option<(f64, Ends)>,
    mass_ratio: f64,
    position: f64,
) -> String {
    let f = bare_frequency(&model_of(lambda2, bending), mode);
    let beam = bending.map_or(String::new(), |(xi, ends)| {
        format!("bending_xi = {xi:?}\nends = \"{}\"\n", ends.name())
    });
    format!(
        "name = \"chart-cell\"\n\n[cable]\nlambda2 = {lambda2:?}\n{beam}\n[device]\nkind = \"tmd\"\n\n\
         [design]\nposition = {position:?}\nmass_ratio = {mass_ratio:?}\n\
         freq_ratio = [{:?}, {:?}]\ndamping_ratio = [{:?}, {:?}]\n\n\
         [objective]\nkind = \"max-min-damping\"\nmodes = [0, {mode}]\n",
        TUNING_RANGE.0 * f,
        TUNING_RANGE.1 * f,
        DAMPING_RANGE.0,
        DAMPING_RANGE.1,
    )
}

/// min(ζ_damper, ζ_n) and both, from the verified solver, with its verdict.
fn verified_tmd(
    model: CableModel<f64>,
    position: f64,
    mass_ratio: f64,
    freq_ratio: f64,
    damping_ratio: f64,
    mode: usize,
) -> (f64, f64, f64, bool) {
    let system = Closed::new(
        model,
        Device::Tmd {
            mass_ratio,
            freq_ratio,
            damping_ratio,
        },
        position,
    );
    let spectrum = solve_modes(&system, mode);
    let damper = spectrum.damper().and_then(|m| m.zeta()).unwrap_or(0.0);
    let cable = spectrum.cable(mode).and_then(|m| m.zeta()).unwrap_or(0.0);
    (damper.min(cable), cable, damper, spectrum.verified)
}

/// The two-degree-of-freedom estimate of a cell's max-min optimum: the TMD on one mode of
/// modal mass mL/2 (taut string), μ_eff = 2μ·sin²(nπr1), whose two roots coalesce at
/// ν = ω_n/(1 + μ_eff), η = √(μ_eff/(1 + μ_eff)) (ω_n the bare frequency at λ²).
pub fn two_mode_estimate(
    model: &CableModel<f64>,
    mode: usize,
    mass_ratio: f64,
    position: f64,
) -> (f64, f64) {
    let shape = (mode as f64 * PI * position).sin();
    let mu_eff = 2.0 * mass_ratio * shape * shape;
    (
        bare_frequency(model, mode) / (1.0 + mu_eff),
        (mu_eff / (1.0 + mu_eff)).sqrt(),
    )
}

/// Refines one cell from its grid optimum (ν, η) and from the two-mode estimate.
fn refine_cell(
    mode: usize,
    lambda2: f64,
    bending: Option<(f64, Ends)>,
    mass_ratio: f64,
    position: f64,
    grid: (f64, f64, f64),
    quadrants: &[(f64, f64)],
) -> TmdCell {
    let (grid_zeta, nu0, eta0) = grid;
    let model = model_of(lambda2, bending);
    let (z0, c0, d0, v0) = verified_tmd(model, position, mass_ratio, nu0, eta0, mode);
    let mut cell = TmdCell {
        mode,
        lambda2,
        mass_ratio,
        position,
        zeta: z0,
        freq_ratio: nu0,
        damping_ratio: eta0,
        zeta_cable: c0,
        zeta_damper: d0,
        grid_zeta,
        refined: false,
        verified: v0,
    };
    let text = cell_case_text(mode, lambda2, bending, mass_ratio, position);
    let Ok(case) = crate::case::parse(&text, "chart cell") else {
        return cell;
    };
    let sc = scenarios(&case);
    let coords = Coordinates::new(&case, sc.len());
    let range = |var| {
        coords
            .coords
            .iter()
            .find(|c| c.var == var)
            .map(|c| (c.lo, c.hi))
            .expect("ν and η are free in a cell's case")
    };
    let ((nu_lo, nu_hi), (eta_lo, eta_hi)) =
        (range(VarName::FreqRatio), range(VarName::DampingRatio));
    // Starts: the grid's best point, and the two-mode estimate (the cell's (ν, η) grid is too
    // coarse for the narrow optimum of a TMD with a tiny modal mass ratio); near a node of
    // the mode, where the max-min has several basins, also each quadrant's best grid point.
    let (nu_est, eta_est) = two_mode_estimate(&model, mode, mass_ratio, position);
    let mut starts = vec![
        (nu0, eta0),
        (nu_est.clamp(nu_lo, nu_hi), eta_est.clamp(eta_lo, eta_hi)),
    ];
    if (mode as f64 * PI * position).sin().abs() < NEAR_NODE {
        starts.extend_from_slice(quadrants);
    }
    for (nu, eta) in starts {
        let mut start = coords.design(&vec![0.5; coords.len()]);
        start.set_var(VarName::FreqRatio, None, nu);
        start.set_var(VarName::DampingRatio, None, eta);
        let u0 = coords.unit(&start);
        let refined = refine(&case, &sc, &coords, &u0, 0, &Quiet);
        let Some(e) = refined.evaluation else {
            continue;
        };
        let d = &e.design;
        if let (Some(nu), Some(eta)) = (d.freq_ratio(), d.eta(0)) {
            let (z, c, dz, v) = verified_tmd(model, position, mass_ratio, nu, eta, mode);
            if z > cell.zeta && (v || !cell.verified) {
                cell.zeta = z;
                cell.freq_ratio = nu;
                cell.damping_ratio = eta;
                cell.zeta_cable = c;
                cell.zeta_damper = dz;
                cell.refined = true;
                cell.verified = v;
            }
        }
    }
    cell
}

/// The sweep job of one chart grid (every cable of its λ² slot the beam of the settings, if
/// any), ranking by the max-min over `targets`.
fn chart_job(
    grid: Grid,
    settings: &ChartSettings,
    modes: usize,
    targets: Vec<usize>,
) -> (Grid, SweepJob) {
    let grid = match settings.bending {
        Some(b) => {
            let cables = grid.values(SLOT_LAMBDA2).len();
            grid.with_bending(vec![Some(b); cables])
        }
        None => grid,
    };
    let points = grid.points();
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        points,
        modes,
        Objective::max_min(targets),
        1,
    );
    (grid, job)
}

/// A cell and its grid optimum (ζ, ν, η).
struct CellStart {
    mode: usize,
    lambda2: f64,
    mass_ratio: f64,
    position: f64,
    grid: (f64, f64, f64),
    /// The best (ν, η) of each quadrant of the cell's grid (other than the best point).
    quadrants: Vec<(f64, f64)>,
}

/// The TMD charts: one sweep per (mode, λ²), then every cell refined.
fn tmd_charts(
    settings: &ChartSettings,
    backend: &mut dyn SweepBackend,
    observer: &dyn ChartObserver,
    totals: &mut (u64, u64, f64, f64),
) -> Result<Vec<TmdCell>, String> {
    let (nu_count, eta_count) = (settings.tuning.count(), settings.damping.count());
    let per_cell = (nu_count * eta_count) as u64;
    let mut grid_best: Vec<CellStart> = Vec::new();
    // Every job computes the highest target mode, so that one compiled kernel serves all.
    let job_modes = settings.modes.iter().copied().max().unwrap_or(1);
    observer.stage("sweep", settings.tmd_points());
    let started = std::time::Instant::now();
    for &mode in &settings.modes {
        for &lambda2 in &settings.lambda2 {
            let f = bare_frequency(&settings.model(lambda2), mode);
            let tuning: Vec<f64> = settings.tuning.values().iter().map(|k| k * f).collect();
            let grid = Grid::new(
                crate::model::ClosedKind::Tmd,
                [
                    AxisSpec::Single(lambda2),
                    AxisSpec::Single(0.5),
                    AxisSpec::Single(0.01),
                    AxisSpec::Single(1.0),
                    settings.damping,
                ],
            )
            .with_slot_values(SLOT_POSITION, settings.positions.clone())
            .with_slot_values(SLOT_MASS_RATIO, settings.mass_ratios.clone())
            .with_slot_values(SLOT_FREQ_RATIO, tuning.clone());
            let (grid, job) = chart_job(grid, settings, job_modes, vec![0, mode]);
            let points = job.points;
            let cells = (points / per_cell) as usize;
            // Per cell: the best point, and the best of each quadrant of its (ν, η) grid.
            // (A cell whose every point failed keeps its first point, so that its μ and r1
            // are its own.)
            let mut best: Vec<[(f64, u64); 5]> = (0..cells as u64)
                .map(|c| [(f64::NEG_INFINITY, c * per_cell); 5])
                .collect();
            let mut sink = |start: u64, rows: &[FieldPoint]| -> std::io::Result<()> {
                for (k, row) in rows.iter().enumerate() {
                    let index = start + k as u64;
                    let cell = (index / per_cell) as usize;
                    let local = (index % per_cell) as usize;
                    let high_nu = local / eta_count >= nu_count / 2;
                    let high_eta = local % eta_count >= eta_count / 2;
                    let q = 1 + 2 * usize::from(high_nu) + usize::from(high_eta);
                    for slot in [0, q] {
                        if row.objective > best[cell][slot].0 {
                            best[cell][slot] = (row.objective, index);
                        }
                    }
                }
                observer.advance(rows.len() as u64);
                Ok(())
            };
            let report =
                run_sweep(&job, backend, Some(&mut sink), &Silent).map_err(|e| e.to_string())?;
            totals.0 += report.points;
            for b in &best {
                let (objective, index) = b[0];
                let p = grid.point(index);
                let quadrants = b[1..]
                    .iter()
                    .filter(|(o, i)| o.is_finite() && *i != index)
                    .map(|&(_, i)| {
                        let q = grid.point(i);
                        (q[SLOT_FREQ_RATIO], q[SLOT_DAMPING])
                    })
                    .collect();
                grid_best.push(CellStart {
                    mode,
                    lambda2,
                    mass_ratio: p[SLOT_MASS_RATIO],
                    position: p[SLOT_POSITION],
                    grid: (objective.max(0.0), p[SLOT_FREQ_RATIO], p[SLOT_DAMPING]),
                    quadrants,
                });
            }
        }
    }
    totals.2 += started.elapsed().as_secs_f64();
    observer.stage("refine", grid_best.len() as u64);
    let started = std::time::Instant::now();
    let cells: Vec<TmdCell> = grid_best
        .par_iter()
        .map(|c| {
            let c = refine_cell(
                c.mode,
                c.lambda2,
                settings.bending,
                c.mass_ratio,
                c.position,
                c.grid,
                &c.quadrants,
            );
            observer.advance(1);
            c
        })
        .collect();
    totals.1 += cells.len() as u64;
    totals.3 += started.elapsed().as_secs_f64();
    Ok(cells)
}

/// ζ_n of a dashpot ξ_v at r1 (verified solver), with the verdict.
/// ζ of cable mode `mode` with a dashpot ξ_v at r1, on a support of stiffness k̄_s in series
/// when `support` is given (a system of one network device), and whether it is verified.
fn viscous_zeta(
    model: CableModel<f64>,
    position: f64,
    coef: f64,
    mode: usize,
    support: Option<f64>,
) -> (f64, bool) {
    let spectrum = match support {
        None => solve_modes(
            &Closed::new(model, Device::Viscous { coef }, position),
            mode,
        ),
        Some(k) => {
            let network = Network::viscous(coef, None, Some(k));
            match System::new(model.lambda2(), 0.0, vec![(position, network)]) {
                Ok(system) => solve_modes(&system, mode),
                Err(_) => return (f64::NAN, false),
            }
        }
    };
    let z = spectrum.cable(mode).and_then(|m| m.zeta()).unwrap_or(0.0);
    (z, spectrum.verified)
}

/// ξ_v of κ at r1 for mode n.
pub fn viscous_coef(kappa: f64, position: f64, mode: usize) -> f64 {
    kappa / (2.0 * PI * PI * mode as f64 * position)
}

/// The optimum of ζ_n over log κ by golden section inside [k_lo, k_hi].
fn viscous_optimum(
    lambda2: f64,
    settings: &ChartSettings,
    position: f64,
    mode: usize,
    (k_lo, k_hi): (f64, f64),
) -> ViscousOptimum {
    let model = model_of(lambda2, settings.bending);
    let zeta_at = |kappa: f64| {
        let coef = viscous_coef(kappa, position, mode);
        viscous_zeta(model, position, coef, mode, settings.support)
    };
    let log_kappa =
        golden_section_max(|lk| zeta_at(lk.exp()).0, k_lo.ln(), k_hi.ln(), GOLDEN_STEPS);
    let kappa = log_kappa.exp();
    let (zeta, verified) = zeta_at(kappa);
    ViscousOptimum {
        mode,
        lambda2,
        position,
        kappa,
        zeta,
        verified,
    }
}

/// The viscous curves: one sweep per (mode, r1) on the backend, on a rigid support or on
/// `settings.support` in series (every cable of the sweep on it), the points it swept added
/// to `swept`.
fn swept_viscous_curves(
    settings: &ChartSettings,
    backend: &mut dyn SweepBackend,
    swept: &mut u64,
) -> Result<Vec<ViscousPoint>, String> {
    let kappa = settings.kappa.values();
    let job_modes = settings.modes.iter().copied().max().unwrap_or(1);
    let mut curves = Vec::new();
    for &mode in &settings.modes {
        for &r1 in &settings.viscous_positions {
            let coefs: Vec<f64> = kappa.iter().map(|&k| viscous_coef(k, r1, mode)).collect();
            let grid = Grid::new(
                crate::model::ClosedKind::Viscous,
                [
                    AxisSpec::Single(0.0),
                    AxisSpec::Single(r1),
                    AxisSpec::Single(0.0),
                    AxisSpec::Single(0.0),
                    AxisSpec::Single(1.0),
                ],
            )
            .with_slot_values(SLOT_LAMBDA2, settings.lambda2.clone())
            .with_slot_values(SLOT_DAMPING, coefs)
            .with_supports(vec![settings.support; settings.lambda2.len()]);
            let (grid, job) = chart_job(grid, settings, job_modes, vec![mode]);
            let points = job.points;
            let mut rows_all: Vec<ViscousPoint> = Vec::with_capacity(points as usize);
            let mut sink = |start: u64, rows: &[FieldPoint]| -> std::io::Result<()> {
                // A point the backend failed to solve leaves a gap, not a NaN.
                for (k, row) in rows
                    .iter()
                    .enumerate()
                    .filter(|(_, r)| r.status == STATUS_OK)
                {
                    let index = start + k as u64;
                    let p = grid.point(index);
                    let i = (index % kappa.len() as u64) as usize;
                    rows_all.push(ViscousPoint {
                        mode,
                        lambda2: p[SLOT_LAMBDA2],
                        position: r1,
                        kappa: kappa[i],
                        zeta: row.zeta[mode],
                    });
                }
                Ok(())
            };
            let report =
                run_sweep(&job, backend, Some(&mut sink), &Silent).map_err(|e| e.to_string())?;
            *swept += report.points;
            curves.extend(rows_all);
        }
    }
    Ok(curves)
}

/// The viscous curves and their optima.
fn viscous_charts(
    settings: &ChartSettings,
    backend: &mut dyn SweepBackend,
    observer: &dyn ChartObserver,
    totals: &mut (u64, u64, f64, f64),
) -> Result<(Vec<ViscousPoint>, Vec<ViscousOptimum>), String> {
    let started = std::time::Instant::now();
    let curves = swept_viscous_curves(settings, backend, &mut totals.0)?;
    totals.2 += started.elapsed().as_secs_f64();
    // The optima: each curve's (charted λ²) and the finer λ² list.
    let mut wanted: Vec<(usize, f64, f64)> = Vec::new();
    for &mode in &settings.modes {
        for &r1 in &settings.viscous_positions {
            for &l2 in settings.lambda2.iter().chain(&settings.optimum_lambda2) {
                if !wanted
                    .iter()
                    .any(|&(m, r, l)| m == mode && r == r1 && l == l2)
                {
                    wanted.push((mode, r1, l2));
                }
            }
        }
    }
    observer.stage("refine viscous", wanted.len() as u64);
    let started = std::time::Instant::now();
    let range = settings.kappa.ends();
    let optima: Vec<ViscousOptimum> = wanted
        .par_iter()
        .map(|&(mode, r1, l2)| {
            let o = viscous_optimum(l2, settings, r1, mode, range);
            observer.advance(1);
            o
        })
        .collect();
    totals.1 += optima.len() as u64;
    totals.3 += started.elapsed().as_secs_f64();
    Ok((curves, optima))
}

/// Runs the charts of `devices` on `backend`.
pub fn compute_charts(
    settings: &ChartSettings,
    devices: &[ClosedKind],
    backend: &mut dyn SweepBackend,
    observer: &dyn ChartObserver,
) -> Result<Charts, String> {
    let mut totals = (0, 0, 0.0, 0.0);
    let tmd = if devices.contains(&ClosedKind::Tmd) {
        tmd_charts(settings, backend, observer, &mut totals)?
    } else {
        Vec::new()
    };
    let (viscous, viscous_optima) = if devices.contains(&ClosedKind::Viscous) {
        viscous_charts(settings, backend, observer, &mut totals)?
    } else {
        (Vec::new(), Vec::new())
    };
    Ok(Charts {
        tmd,
        viscous,
        viscous_optima,
        points: totals.0,
        refined: totals.1,
        sweep_seconds: totals.2,
        refine_seconds: totals.3,
    })
}

/// Bilinear interpolation of a TMD chart (mode, λ² as charted) at (μ, r1), in log μ and r1;
/// `None` outside the chart.
pub fn interpolate(cells: &[TmdCell], mode: usize, lambda2: f64, mu: f64, r1: f64) -> Option<f64> {
    let chart: Vec<&TmdCell> = cells
        .iter()
        .filter(|c| c.mode == mode && c.lambda2 == lambda2)
        .collect();
    let mut mus: Vec<f64> = chart.iter().map(|c| c.mass_ratio).collect();
    let mut rs: Vec<f64> = chart.iter().map(|c| c.position).collect();
    for v in [&mut mus, &mut rs] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    let bracket = |v: &[f64], x: f64| -> Option<(usize, f64)> {
        let i = v.windows(2).position(|w| x >= w[0] && x <= w[1])?;
        Some((i, (x - v[i]) / (v[i + 1] - v[i])))
    };
    let lmus: Vec<f64> = mus.iter().map(|m| m.ln()).collect();
    let (i, t) = bracket(&lmus, mu.ln())?;
    let (j, s) = bracket(&rs, r1)?;
    let at = |a: usize, b: usize| -> Option<f64> {
        chart
            .iter()
            .find(|c| c.mass_ratio == mus[a] && c.position == rs[b])
            .map(|c| c.zeta)
    };
    Some(
        (1.0 - t) * (1.0 - s) * at(i, j)?
            + t * (1.0 - s) * at(i + 1, j)?
            + (1.0 - t) * s * at(i, j + 1)?
            + t * s * at(i + 1, j + 1)?,
    )
}

/// Linear interpolation in λ² between the two charted λ² that bracket `lambda2` (the chart
/// itself when `lambda2` is charted); `None` outside the charted λ² or the chart.
pub fn interpolate_lambda2(
    cells: &[TmdCell],
    mode: usize,
    lambda2: f64,
    mu: f64,
    r1: f64,
) -> Option<f64> {
    let mut ls: Vec<f64> = cells
        .iter()
        .filter(|c| c.mode == mode)
        .map(|c| c.lambda2)
        .collect();
    ls.sort_by(f64::total_cmp);
    ls.dedup();
    if let Some(&l) = ls.iter().find(|&&l| l == lambda2) {
        return interpolate(cells, mode, l, mu, r1);
    }
    let i = ls
        .windows(2)
        .position(|w| lambda2 > w[0] && lambda2 < w[1])?;
    let t = (lambda2 - ls[i]) / (ls[i + 1] - ls[i]);
    Some(
        (1.0 - t) * interpolate(cells, mode, ls[i], mu, r1)?
            + t * interpolate(cells, mode, ls[i + 1], mu, r1)?,
    )
}

/// The worked example of the charts: the 93 m example cable, its TMD at a chosen position,
/// the least μ the chart says meets Sc ≥ 10 with a margin, and `run` of that design.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WorkedExample {
    /// The cable's λ².
    pub lambda2: f64,
    /// ζ required for Sc ≥ 10.
    pub zeta_required: f64,
    /// The chosen position.
    pub position: f64,
    /// The margin asked of the chart's ζ over ζ_req (a factor).
    pub margin_factor: f64,
    /// The μ read off the chart.
    pub mass_ratio: f64,
    /// The chart's ζ there (interpolated, in λ² too).
    pub chart_zeta: f64,
    /// `run`'s verified ζ of mode 1 (the max-min with the damper mode) for that design.
    pub run_zeta: f64,
    /// `run`'s ν and η.
    pub run_freq_ratio: f64,
    /// See `run_freq_ratio`.
    pub run_damping_ratio: f64,
    /// Whether `run` says the requirement is met.
    pub requirement_met: bool,
    /// The case file `run` was given.
    pub case_text: String,
}

/// Position of the worked example: 4 % of the span from the anchorage (3.7 m on the 93 m
/// cable, within reach of a lift from the deck).
pub const EXAMPLE_POSITION: f64 = 0.04;
/// The worked example asks the chart for this factor over ζ_req.
pub const EXAMPLE_MARGIN: f64 = 1.2;

/// The example case's cable with a TMD fixed at r1 and μ (ν and η free, as `run` designs
/// them) and the example's objective and requirement.
pub fn example_case_text(position: f64, mass_ratio: f64) -> String {
    let base = crate::case::EXAMPLE_CASE;
    let cable = base
        .find("[cable]")
        .expect("the example case has a cable section");
    let design = base
        .find("[design]")
        .expect("the example case has a design section");
    let objective = base
        .find("# The damper mode")
        .or_else(|| base.find("[objective]"))
        .expect("the example case has an objective");
    format!(
        "# The charts' worked example: the 93 m example cable (Wu 2006, Table 5-6) with the TMD-MR\n\
         # the mode-1 chart gives for Sc >= 10 at r1 = {position}: mu read off the chart, the\n\
         # tuning and the MR element's damping free.\n\
         name = \"charts-worked-example\"\n\
         description = \"93 m example cable, TMD-MR at r1 = {position}, mu = {mass_ratio} from the design charts\"\n\n\
         {}[design]\nposition = {position}\nmass_ratio = {mass_ratio}\nfreq_ratio = [0.8, 1.2]\ndamping_ratio = [0.01, 0.5]\n\n{}",
        &base[cable..design],
        &base[objective..]
    )
}

/// The worked example on `backend`; `None` where the charts lack mode 1 or the λ² and
/// positions it needs.
pub fn worked_example(
    cells: &[TmdCell],
    backend: &mut dyn SweepBackend,
) -> Result<Option<WorkedExample>, String> {
    let base = crate::case::parse(crate::case::EXAMPLE_CASE, "the example case")
        .map_err(|e| e.to_string())?;
    let lambda2 = base.file.cable.lambda2_at(1.0);
    let zeta_required = base.file.requirement.map_or(0.0, |r| r.zeta);
    let r1 = EXAMPLE_POSITION;
    let chart = |mu: f64| interpolate_lambda2(cells, 1, lambda2, mu, r1);
    let (lo, hi) = MASS_RATIO_RANGE;
    let target = EXAMPLE_MARGIN * zeta_required;
    let (Some(z_lo), Some(z_hi)) = (chart(lo), chart(hi)) else {
        return Ok(None);
    };
    let mu = if z_lo >= target {
        lo
    } else if z_hi < target {
        return Ok(None);
    } else {
        crate::numerics::edge(
            |mu| chart(mu).is_some_and(|z| z >= target),
            hi,
            lo,
            50,
            true,
        )
        .0
    };
    // Read off to three significant digits, rounded up.
    let scale = 10f64.powi(2 - mu.log10().floor() as i32);
    let mu = (mu * scale).ceil() / scale;
    let case_text = example_case_text(r1, mu);
    let case = crate::case::parse(&case_text, "the worked example").map_err(|e| e.to_string())?;
    let result =
        crate::refine::pipeline::run_case(&case, backend, &Quiet).map_err(|e| e.to_string())?;
    let d = &result.evaluation.design;
    Ok(Some(WorkedExample {
        lambda2,
        zeta_required,
        position: r1,
        margin_factor: EXAMPLE_MARGIN,
        mass_ratio: mu,
        chart_zeta: chart(mu).unwrap_or(f64::NAN),
        run_zeta: result.objective,
        run_freq_ratio: d.freq_ratio().unwrap_or(f64::NAN),
        run_damping_ratio: d.eta(0).unwrap_or(f64::NAN),
        requirement_met: result.requirement_met,
        case_text,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::CpuBackend;
    use crate::sweep::Precision;

    #[test]
    fn the_viscous_optimum_matches_krenk_and_vanishes_at_four_pi_squared() {
        // docs/model.md §8: max ζ1/r1 = 0.5106 at r1 = 0.02 (taut), κ ≈ 1; zero at λ² = 4π².
        let settings = ChartSettings::new(vec![1], vec![0.0], 1.0);
        let o = viscous_optimum(0.0, &settings, 0.02, 1, KAPPA_RANGE);
        assert!((o.zeta / 0.02 - 0.5106).abs() < 5e-4, "{o:?}");
        assert!((o.kappa - 1.0).abs() < 0.05, "{o:?}");
        let o = viscous_optimum(4.0 * PI * PI, &settings, 0.02, 1, KAPPA_RANGE);
        assert!(o.zeta < 1e-4, "{o:?}");
    }

    #[test]
    fn a_tmd_cell_refines_to_the_two_mode_pole_placement_optimum() {
        // A light TMD at mid-span on the taut cable, mode 1: μ_eff = 2μ (modal mass mL/2 at
        // the antinode). The max-min optimum of a TMD on one mode is where its two roots
        // coalesce: ν = 1/(1 + μ_eff), η = √(μ_eff/(1 + μ_eff)), both modes at ζ = η/2
        // (the two-degree-of-freedom model; not Den Hartog's H∞ tuning).
        let settings = ChartSettings {
            modes: vec![1],
            lambda2: vec![0.0],
            mass_ratios: vec![0.01],
            positions: vec![0.5],
            ..ChartSettings::new(vec![1], vec![0.0], 1.0)
        };
        let mut cpu = CpuBackend::new(Precision::F64);
        let charts = compute_charts(&settings, &[ClosedKind::Tmd], &mut cpu, &NoProgress).unwrap();
        let c = &charts.tmd[0];
        assert!(c.verified && c.zeta >= c.grid_zeta - 1e-9, "{c:?}");
        let mu_eff: f64 = 0.02;
        let eta = (mu_eff / (1.0 + mu_eff)).sqrt();
        assert!((c.damping_ratio / eta - 1.0).abs() < 0.05, "{c:?} vs {eta}");
        assert!(
            (c.zeta / (eta / 2.0) - 1.0).abs() < 0.05,
            "{c:?} vs {}",
            eta / 2.0
        );
        assert!((c.freq_ratio - 1.0 / (1.0 + mu_eff)).abs() < 0.01, "{c:?}");
        // Both modes share the damping at the max-min optimum.
        assert!((c.zeta_cable - c.zeta_damper).abs() < 0.1 * c.zeta, "{c:?}");
    }
}
