//! A device beside a dashpot on the one-device kernels: which sweep slot each free axis of
//! a list moves ([`pair_jobs`]), so that the GPU (or the CPU backend of the one-device sweep)
//! evaluates the list's grid as one-device sweeps with a dashpot ([`sweep_pairs`]).

use super::*;

/// The pair's parameters a sweep slot or a cable carries: the device's position, μ, ν, η
/// (a TMD) or ξ (a dashpot), and the dashpot's position and ξ.
const PAIR_PARAMS: usize = 7;

/// Two pair parameters are one within rounding (η comes back from the network as c/(μν)).
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

fn pair_params(system: &Closed<f64>) -> [f64; PAIR_PARAMS] {
    let d = system.dashpot.expect("a pair has its dashpot");
    let (mu, nu, eta, xi) = match system.device {
        Device::Tmd {
            mass_ratio,
            freq_ratio,
            damping_ratio,
        } => (mass_ratio, freq_ratio, damping_ratio, 0.0),
        Device::Viscous { coef } => (0.0, 0.0, 0.0, coef),
        _ => unreachable!("a pair's closed form has a TMD or a dashpot"),
    };
    [system.position, mu, nu, eta, xi, d.position, d.coef]
}

/// A several-device problem as one sweep job per scenario on the one-device kernels with a
/// dashpot beside the device, and how a job's points map back to the problem's grid.
pub struct PairJobs {
    /// One job per scenario.
    pub jobs: Vec<SweepJob>,
    /// The problem's axis each of the job's five slots follows (slot 0: none, its cables
    /// follow the dashpot's axes).
    slot_axis: [Option<usize>; AXES],
    /// The problem's axes of the dashpot's position and ξ: cable = i_position·n_ξ + i_ξ.
    dashpot_axes: [Option<usize>; 2],
    /// n_ξ: the dashpot ξ values per dashpot position.
    n_xi: usize,
}

/// The problem as [`PairJobs`], or why it cannot run on the GPU kernels: every scenario's
/// system must be a TMD or a dashpot beside a plain dashpot ([`System::closed_form`]), each free
/// parameter must move one parameter of the pair alone (checked on the grid's corners and
/// sixteen of its points), the objective must rank by damping, and no stroke or force limit
/// may be given (the kernels compute no mode shapes).
pub fn pair_jobs(problem: &ListProblem) -> Result<PairJobs, String> {
    let case = problem.case;
    kernels_take(case)?;
    let count = solved_modes(case);
    let r = problem.resolution();
    let d = problem.axes.len();
    let middle = vec![0.5; d];
    let (_, kind, device) = params_at(problem, &middle, 0)?;
    let moves = declared_moves(problem, device)?;
    // Slots: position, μ, ν, η; ξ of a dashpot device in the damping slot.
    let slot_of = |k: usize| match k {
        0 => Some(SLOT_POSITION),
        1 => Some(SLOT_MASS_RATIO),
        2 => Some(SLOT_FREQ_RATIO),
        3 | 4 => Some(SLOT_DAMPING),
        _ => None,
    };
    let mut slot_axis = [None; AXES];
    let mut dashpot_axes = [None; 2];
    for (a, &k) in moves.iter().enumerate() {
        let taken = match slot_of(k) {
            Some(slot) => slot_axis[slot].replace(a),
            None => dashpot_axes[k - 5].replace(a),
        };
        if taken.is_some() {
            return Err(format!("two free parameters move the pair's parameter {k}"));
        }
    }
    let count_of = |axis: Option<usize>| if axis.is_some() { r } else { 1 };
    let dash_n = [count_of(dashpot_axes[0]), count_of(dashpot_axes[1])];
    let jobs = (0..problem.scenarios.len())
        .map(|s| scenario_job(problem, s, kind, (&slot_axis, &dashpot_axes), (count, r)))
        .collect::<Result<Vec<_>, _>>()?;
    let out = PairJobs {
        jobs,
        slot_axis,
        dashpot_axes,
        n_xi: dash_n[1],
    };
    check_uncoupled(problem, &out)?;
    Ok(out)
}

/// Refuses what the kernels do not compute: min-mass, stroke and force limits, bending, more
/// modes than they hold.
fn kernels_take(case: &ListCase) -> Result<(), String> {
    if case.objective.kind == ObjectiveKind::MinMass {
        return Err("min-mass ranks by mass, which the kernels do not".into());
    }
    if case.limits.is_some() {
        return Err(
            "stroke and force limits need mode shapes, which the kernels do not compute".into(),
        );
    }
    if case.bending.is_some() {
        return Err(
            "the kernels sweep several devices on the string and the sagging cable, not with bending stiffness".into(),
        );
    }
    let count = solved_modes(case);
    if count > MAX_MODES {
        return Err(format!(
            "{count} modes: the kernels sweep at most {MAX_MODES}"
        ));
    }
    Ok(())
}

/// The pair's parameters at unit coordinates `u` in scenario `s`, the device's kind and its
/// index in the list (the other is the dashpot).
fn params_at(
    problem: &ListProblem,
    u: &[f64],
    s: usize,
) -> Result<([f64; PAIR_PARAMS], ClosedKind, usize), String> {
    let system = problem.system(&problem.values(u), s, false)?;
    let beside = system.closed_form().filter(|(c, _)| c.dashpot.is_some());
    let (closed, device) = beside.ok_or_else(|| {
        "the kernels sweep a TMD or a dashpot beside a plain dashpot, and this list is neither"
            .to_string()
    })?;
    let kind = if closed.device.has_damper_mode() {
        ClosedKind::Tmd
    } else {
        ClosedKind::Viscous
    };
    Ok((pair_params(&closed), kind, device))
}

/// Which pair parameter each axis moves, from its declaration (a device and a
/// [`VarName`]): the device's position, μ, ν, η or ξ, or the dashpot's position or ξ.
/// [`check_uncoupled`] then checks on the grid that each moves that one alone.
fn declared_moves(problem: &ListProblem, device: usize) -> Result<Vec<usize>, String> {
    let template = |a: &Axis| &problem.case.devices[a.device];
    problem
        .axes
        .iter()
        .map(|a| {
            let name = template(a).params[a.param].0;
            let k = match (a.device == device, name) {
                (true, VarName::Position) => Some(0),
                (true, VarName::MassRatio | VarName::InertanceRatio) => Some(1),
                (true, VarName::FreqRatio) => Some(2),
                (true, VarName::DampingRatio) => Some(3),
                (true, VarName::ViscousCoef) => Some(4),
                (false, VarName::Position) => Some(5),
                (false, VarName::ViscousCoef) => Some(6),
                _ => None,
            };
            k.ok_or_else(|| format!("{}: the pair kernel has no slot for it", a.name))
        })
        .collect()
}

/// Scenario `s`'s one-device sweep job: each slot's table of values along its axis (one
/// value without), the dashpots of the dashpot axes, λ² of the scenario; `count` modes and
/// `r` values per axis.
fn scenario_job(
    problem: &ListProblem,
    s: usize,
    kind: ClosedKind,
    (slot_axis, dashpot_axes): (&[Option<usize>; AXES], &[Option<usize>; 2]),
    (count, r): (usize, usize),
) -> Result<SweepJob, String> {
    let middle = vec![0.5; problem.axes.len()];
    let count_of = |axis: Option<usize>| if axis.is_some() { r } else { 1 };
    let dash_n = [count_of(dashpot_axes[0]), count_of(dashpot_axes[1])];
    // The value of pair parameter k with its axis (if any) at grid index i.
    let value = |k: usize, axis: Option<usize>, i: usize| -> Result<f64, String> {
        let mut u = middle.clone();
        if let Some(a) = axis {
            u[a] = problem.grid_unit(i);
        }
        Ok(params_at(problem, &u, s)?.0[k])
    };
    let mut tables: [Vec<f64>; AXES] = Default::default();
    for slot in 1..AXES {
        let k = match (slot, kind) {
            (SLOT_POSITION, _) => 0,
            (SLOT_MASS_RATIO, _) => 1,
            (SLOT_FREQ_RATIO, _) => 2,
            (_, ClosedKind::Tmd) => 3,
            (_, ClosedKind::Viscous) => 4,
        };
        tables[slot] = (0..count_of(slot_axis[slot]))
            .map(|i| value(k, slot_axis[slot], i))
            .collect::<Result<_, _>>()?;
    }
    let mut dashpots = Vec::with_capacity(dash_n[0] * dash_n[1]);
    for i in 0..dash_n[0] {
        for j in 0..dash_n[1] {
            let mut u = middle.clone();
            if let Some(a) = dashpot_axes[0] {
                u[a] = problem.grid_unit(i);
            }
            if let Some(a) = dashpot_axes[1] {
                u[a] = problem.grid_unit(j);
            }
            let p = params_at(problem, &u, s)?.0;
            dashpots.push(Some(Dashpot {
                position: p[5],
                coef: p[6],
            }));
        }
    }
    tables[SLOT_LAMBDA2] = vec![problem.scenarios[s].cable.lambda2; dashpots.len()];
    let spec = |slot: usize| AxisSpec::Single(tables[slot][0]);
    let mut grid = Grid::new(kind, std::array::from_fn(spec));
    for (slot, t) in tables.iter().enumerate() {
        grid = grid.with_slot_values(slot, t.clone());
    }
    let grid = grid.with_dashpots(dashpots);
    let points = grid.points();
    Ok(SweepJob::new(
        grid,
        Sampling::Grid,
        points,
        count,
        problem.case.objective.clone(),
        1,
    ))
}

/// Refuses a list whose parameters do not each follow their own axis alone: checked at the
/// corners and sixteen grid points against the jobs' decoding.
fn check_uncoupled(problem: &ListProblem, out: &PairJobs) -> Result<(), String> {
    let (d, r) = (problem.axes.len(), problem.resolution());
    let mut probes: Vec<Vec<usize>> = vec![vec![0; d], vec![r - 1; d]];
    let mut h = 0x9E37_79B9_u64;
    for _ in 0..16 {
        probes.push(
            (0..d)
                .map(|_| {
                    h = h
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    ((h >> 33) % r as u64) as usize
                })
                .collect(),
        );
    }
    for idx in &probes {
        let u: Vec<f64> = idx.iter().map(|&i| problem.grid_unit(i)).collect();
        for s in 0..problem.scenarios.len() {
            let want = params_at(problem, &u, s)?.0;
            let got = pair_params(&out.jobs[s].system::<f64>(&out.digits(idx)));
            if !want.iter().zip(&got).all(|(&a, &b)| same(a, b)) {
                return Err("the device list's parameters are coupled (a free parameter moves another through the tension or the units)".into());
            }
        }
    }
    Ok(())
}

impl PairJobs {
    /// A job's slot digits for the problem's grid indices `idx` (one per axis).
    fn digits(&self, idx: &[usize]) -> [usize; AXES] {
        let mut digits = [0; AXES];
        for (slot, axis) in self.slot_axis.iter().enumerate() {
            if let Some(a) = axis {
                digits[slot] = idx[*a];
            }
        }
        let i = self.dashpot_axes[0].map_or(0, |a| idx[a]);
        let j = self.dashpot_axes[1].map_or(0, |a| idx[a]);
        digits[SLOT_LAMBDA2] = i * self.n_xi + j;
        digits
    }

    /// The problem's grid indices (`axes` of them) of a job's slot digits.
    fn indices(&self, digits: &[usize; AXES], axes: usize) -> Vec<usize> {
        let mut idx = vec![0; axes];
        for (slot, axis) in self.slot_axis.iter().enumerate() {
            if let Some(a) = axis {
                idx[*a] = digits[slot];
            }
        }
        if let Some(a) = self.dashpot_axes[0] {
            idx[a] = digits[SLOT_LAMBDA2] / self.n_xi;
        }
        if let Some(a) = self.dashpot_axes[1] {
            idx[a] = digits[SLOT_LAMBDA2] % self.n_xi;
        }
        idx
    }
}

/// The sweep on `backend` through [`pair_jobs`]: every scenario's job with its field, each
/// point ranked by its worst piece over the scenarios (max-min and weighted), the best
/// points' unit coordinates kept.
pub fn sweep_pairs(
    problem: &ListProblem,
    jobs: &PairJobs,
    backend: &mut dyn crate::sweep::SweepBackend,
) -> Result<ListSweep, ListRunError> {
    let start = Instant::now();
    let d = problem.axes.len();
    let points = jobs.jobs[0].points;
    let pieces_of = problem.case.objective.pieces();
    let mut rank = vec![f64::INFINITY; points as usize];
    for job in &jobs.jobs {
        let mut sink = |first: u64, rows: &[crate::sweep::FieldPoint]| -> std::io::Result<()> {
            for (k, row) in rows.iter().enumerate() {
                let i = first as usize + k;
                let z: Option<Vec<f64>> = problem
                    .case
                    .objective
                    .modes
                    .iter()
                    .map(|&n| Some(row.zeta[n]).filter(|z| z.is_finite()))
                    .collect();
                // A point failed in any scenario stays failed (f64::min would drop the NaN).
                rank[i] = match (row.status == STATUS_OK && !rank[i].is_nan(), z) {
                    (true, Some(z)) => pieces_of
                        .iter()
                        .map(|p| p.value(&z))
                        .fold(rank[i], f64::min),
                    _ => f64::NAN,
                };
            }
            Ok(())
        };
        run_sweep(job, backend, Some(&mut sink), &crate::sweep::Silent)
            .map_err(|e| ListRunError::NothingEvaluated(format!("the GPU sweep: {e}")))?;
    }
    let ok: Vec<(Vec<f64>, f64)> = rank
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .map(|(i, &v)| {
            let digits = jobs.jobs[0].digits(i as u64);
            let u = jobs
                .indices(&digits, d)
                .into_iter()
                .map(|i| problem.grid_unit(i))
                .collect();
            (u, v)
        })
        .collect();
    let failed = points - ok.len() as u64;
    if ok.is_empty() {
        return Err(ListRunError::NothingEvaluated(
            "the point solver found the listed modes of no grid point".into(),
        ));
    }
    Ok(best_of(problem, ok, "gpu", points, failed, start))
}
