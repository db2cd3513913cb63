//! The dissertation's parametric study regenerated: every figure of chapters 5, 7 and 8 and
//! §6.5 as curves, and every number the dissertation prints for them compared with the value
//! computed here.
//!
//! A figure's curves are one-parameter families of designs. Each family is swept on the
//! chosen backend ([`Study::sweep`]): the parameter's points become a grid whose varying slots
//! are read along its diagonal (a curve that moves two slots at once, like the stiffness
//! strategies, sweeps the N × N grid of their values and keeps the N points on it). The
//! compared numbers never come from a backend: each is a verified solve of the f64 root
//! finder ([`Study::verified`]), a golden-section optimum on it ([`Study::maximise`]), or the
//! closed-form forced response (§6.5, Table 8-1).
//!
//! An item agrees when the computed value rounds to the published one: within half a unit of
//! the last digit the dissertation prints. Where the dissertation is wrong or ambiguous the
//! item says so in its note and the other reading is an item of its own.

pub mod chapter5;
pub mod chapter7;
pub mod chapter8;

use crate::model::{CableModel, Closed, ClosedKind, Complex, Device, Objective};
use crate::numerics::golden_section_max;
use crate::roots::solve_modes;
use crate::sweep::grid::{AXES, SLOT_DAMPING, SLOT_FREQ_RATIO, SLOT_LAMBDA2, SLOT_MASS_RATIO};
use crate::sweep::point::STATUS_OK;
use crate::sweep::{
    AxisSpec, FieldPoint, Grid, Sampling, Silent, SweepBackend, SweepJob, modal_values, run_sweep,
};
use serde::Serialize;
use std::time::Instant;

/// A design point of a curve: the sweep's slots (λ², r1, μ, ν, η or ξ_v).
pub type Point = [f64; AXES];

/// A TMD design point.
pub fn tmd_point(lambda2: f64, r1: f64, mu: f64, nu: f64, eta: f64) -> Point {
    [lambda2, r1, mu, nu, eta]
}

/// A viscous damper's design point.
pub fn viscous_point(lambda2: f64, r1: f64, coef: f64) -> Point {
    [lambda2, r1, 0.0, 0.0, coef]
}

/// The system of a design point.
pub fn system_of(device: ClosedKind, p: &Point) -> Closed<f64> {
    let device = match device {
        ClosedKind::Tmd => Device::Tmd {
            mass_ratio: p[SLOT_MASS_RATIO],
            freq_ratio: p[SLOT_FREQ_RATIO],
            damping_ratio: p[SLOT_DAMPING],
        },
        ClosedKind::Viscous => Device::Viscous {
            coef: p[SLOT_DAMPING],
        },
    };
    Closed::new(CableModel::from_lambda2(p[SLOT_LAMBDA2]), device, p[1])
}

/// `n` values from `lo` to `hi`, evenly spaced (or evenly in log when `log`).
pub fn spaced(lo: f64, hi: f64, n: usize, log: bool) -> Vec<f64> {
    let spec = if log {
        AxisSpec::Log {
            from: lo,
            to: hi,
            count: n,
        }
    } else {
        AxisSpec::Linear {
            from: lo,
            to: hi,
            count: n,
        }
    };
    spec.values()
}

/// One figure panel, drawn as an SVG and written as a CSV.
#[derive(Clone, Debug, Serialize)]
pub struct Plot {
    /// File stem (`fig-5-04`).
    pub file: String,
    /// The dissertation's figure (`Fig. 5-4`, `Fig. 7-1(a)`).
    pub figure: String,
    /// What it shows, with the parameters.
    pub caption: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Upper end of the y axis, where the dissertation cuts it.
    pub y_max: Option<f64>,
    /// The abscissae.
    pub x: Vec<f64>,
    /// Named series over `x` (NaN: no value there).
    pub series: Vec<(String, Vec<f64>)>,
}

/// A published number and the value computed here.
#[derive(Clone, Debug, Serialize)]
pub struct Item {
    /// Which table row, figure or passage (`Table 5-4 row 3`, `Fig. 7-7(a)`).
    pub id: String,
    /// What the number is, with its unit.
    pub quantity: String,
    /// Where the dissertation prints it (page or section).
    pub source: String,
    /// The published value, in the unit of `quantity`.
    pub published: f64,
    /// As printed (its digits set the tolerance).
    pub printed: String,
    /// The value computed here.
    pub computed: f64,
    /// Half a unit of the last printed digit (or the stated tolerance of a rough value).
    pub tolerance: f64,
    /// |computed − published| ≤ tolerance.
    pub agrees: bool,
    /// How it was computed, and what is wrong or ambiguous in the published value.
    pub note: String,
}

/// Half a unit of the last digit of a printed number.
pub fn printed_tolerance(printed: &str) -> f64 {
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    0.5 * 10f64.powi(-(decimals as i32))
}

/// A sweep's per-point ζ and |S|, index 0 the damper mode (NaN: not found).
#[derive(Clone, Debug)]
pub struct CurveValues {
    /// ζ[point][mode index].
    pub zeta: Vec<Vec<f64>>,
    /// |S|[point][mode index].
    pub freq: Vec<Vec<f64>>,
}

impl CurveValues {
    /// ζ of mode index `k` along the curve.
    pub fn zeta_of(&self, k: usize) -> Vec<f64> {
        self.zeta.iter().map(|z| z[k]).collect()
    }
    /// |S| of mode index `k` along the curve.
    pub fn freq_of(&self, k: usize) -> Vec<f64> {
        self.freq.iter().map(|z| z[k]).collect()
    }
    /// The index of the largest ζ of mode index `k`.
    pub fn argmax(&self, k: usize) -> Option<usize> {
        (0..self.zeta.len())
            .filter(|&i| self.zeta[i][k].is_finite())
            .max_by(|&a, &b| self.zeta[a][k].total_cmp(&self.zeta[b][k]))
    }
}

/// Progress of a study, item by item.
pub trait StudyObserver: Sync {
    /// A new stage with `total` steps.
    fn stage(&self, _name: &str, _total: u64) {}
    /// `n` more steps done.
    fn advance(&self, _n: u64) {}
}

/// No progress report.
pub struct NoProgress;
impl StudyObserver for NoProgress {}

/// The study being regenerated: plots, items and the work they took.
pub struct Study<'a> {
    backend: &'a mut dyn SweepBackend,
    observer: &'a dyn StudyObserver,
    /// What the chapter being drawn calls the damper mode (ch. 5 "mode 1,2", ch. 7 "mode 0").
    pub damper_name: &'static str,
    /// What it has computed so far.
    pub out: Reproduction,
}

impl<'a> Study<'a> {
    /// An empty study on `backend`, reporting each plot to `observer`.
    pub fn new(backend: &'a mut dyn SweepBackend, observer: &'a dyn StudyObserver) -> Self {
        Self {
            backend,
            observer,
            damper_name: "damper",
            out: Reproduction::default(),
        }
    }

    /// ζ and |S| of modes 0..=`modes` along a curve of design points, on the backend.
    pub fn sweep(
        &mut self,
        device: ClosedKind,
        curve: &[Point],
        modes: usize,
    ) -> Result<CurveValues, String> {
        let n = curve.len();
        let varying: Vec<usize> = (0..AXES)
            .filter(|&s| curve.iter().any(|p| p[s] != curve[0][s]))
            .collect();
        if varying.len() > 2 {
            return Err(format!(
                "a curve moves {} design slots; at most 2",
                varying.len()
            ));
        }
        let mut grid = Grid::new(device, curve[0].map(AxisSpec::Single));
        for &s in &varying {
            grid = grid.with_slot_values(s, curve.iter().map(|p| p[s]).collect());
        }
        let points = grid.points();
        // One mode count for every curve: a GPU backend then compiles one kernel per device
        // kind, not one per count (lavapipe takes seconds for each).
        let job = SweepJob::new(
            grid.clone(),
            Sampling::Grid,
            points,
            SWEEP_MODES.max(modes),
            Objective::max_min(vec![1]),
            1,
        );
        // The curve's i-th point is the grid point whose varying digits are all i.
        let mut wanted = vec![u64::MAX; n];
        for (i, w) in wanted.iter_mut().enumerate() {
            let mut digits = [0; AXES];
            for &s in &varying {
                digits[s] = i;
            }
            if !varying.is_empty() || i == 0 {
                *w = grid.index_of(&digits);
            }
        }
        let nan = vec![f64::NAN; modes + 1];
        let mut values = CurveValues {
            zeta: vec![nan.clone(); n],
            freq: vec![nan; n],
        };
        let mut sink = |start: u64, rows: &[FieldPoint]| -> std::io::Result<()> {
            for (i, &w) in wanted.iter().enumerate() {
                if w >= start && w < start + rows.len() as u64 {
                    let row = &rows[(w - start) as usize];
                    if row.status == STATUS_OK {
                        values.zeta[i] = row.zeta[..=modes].to_vec();
                        values.freq[i] = row.freq[..=modes].to_vec();
                    }
                }
            }
            Ok(())
        };
        let started = Instant::now();
        let report =
            run_sweep(&job, self.backend, Some(&mut sink), &Silent).map_err(|e| e.to_string())?;
        self.out.points += report.points;
        self.out.sweep_seconds += started.elapsed().as_secs_f64();
        if varying.is_empty() {
            let (z, f) = (values.zeta[0].clone(), values.freq[0].clone());
            values.zeta.fill(z);
            values.freq.fill(f);
        }
        Ok(values)
    }

    /// ζ of mode index `k` (0 the damper mode) at a design point, from the verified solver
    /// (NaN where the mode is not found).
    pub fn verified(&mut self, device: ClosedKind, p: &Point, k: usize) -> f64 {
        let started = Instant::now();
        let system = system_of(device, p);
        let spectrum = solve_modes(&system, k.max(1));
        self.out.solves += 1;
        self.out.solve_seconds += started.elapsed().as_secs_f64();
        modal_values(&spectrum, k.max(1), system.device.has_damper_mode()).0[k].unwrap_or(f64::NAN)
    }

    /// The maximum of ζ of mode index `k` over a parameter t ∈ [lo, hi] (golden section on
    /// the verified solver, in log t when `log`): (t*, ζ*).
    pub fn maximise(
        &mut self,
        device: ClosedKind,
        point: impl Fn(f64) -> Point,
        k: usize,
        (lo, hi): (f64, f64),
        log: bool,
    ) -> (f64, f64) {
        let (map, unmap) = scale(log);
        let u = golden_section_max(
            |u| {
                let z = self.verified(device, &point(unmap(u)), k);
                if z.is_finite() { z } else { f64::NEG_INFINITY }
            },
            map(lo),
            map(hi),
            GOLDEN_STEPS,
        );
        let t = unmap(u);
        (t, self.verified(device, &point(t), k))
    }

    /// The maximum of ζ of mode index `k` along a swept curve: the best swept point, refined
    /// between its neighbours on the verified solver. `param` are the curve's parameter
    /// values, `point` maps a parameter to its design.
    pub fn curve_max(
        &mut self,
        device: ClosedKind,
        values: &CurveValues,
        param: &[f64],
        point: impl Fn(f64) -> Point,
        k: usize,
        log: bool,
    ) -> (f64, f64) {
        let i = values.argmax(k).unwrap_or(0);
        let lo = param[i.saturating_sub(1)];
        let hi = param[(i + 1).min(param.len() - 1)];
        self.maximise(device, point, k, (lo.min(hi), lo.max(hi)), log)
    }

    /// Where ζ of mode index `k` crosses `target` on t ∈ [lo, hi]: bisection on the
    /// verified solver (at the midpoint in log t when `log`), NaN when ζ(lo) and ζ(hi) lie
    /// on the same side.
    pub fn crossing(
        &mut self,
        device: ClosedKind,
        point: &dyn Fn(f64) -> Point,
        k: usize,
        target: f64,
        (lo, hi): (f64, f64),
        log: bool,
    ) -> f64 {
        let below = self.verified(device, &point(lo), k) < target;
        if (self.verified(device, &point(hi), k) < target) == below {
            return f64::NAN;
        }
        let same_side = |t: f64| (self.verified(device, &point(t), k) < target) == below;
        crate::numerics::middle(
            crate::numerics::edge(same_side, lo, hi, BISECTIONS, log),
            log,
        )
    }

    /// The root of mode index `k` at the curve's parameter `base`, followed by continuation
    /// along the curve to each of `ts` (the dissertation's stiffness and mass sweeps follow
    /// a branch from the basic set, docs/model.md §5): ζ at each t, NaN past a stall.
    pub fn followed(
        &mut self,
        device: ClosedKind,
        point: &dyn Fn(f64) -> Point,
        base: f64,
        k: usize,
        ts: &[f64],
        log: bool,
    ) -> Vec<f64> {
        let roots = self.branch(device, point, base, k, ts, log);
        roots
            .iter()
            .map(|s| s.map_or(f64::NAN, crate::roots::damping_ratio))
            .collect()
    }

    /// The roots behind [`Study::followed`] (None past a stall).
    fn branch(
        &mut self,
        device: ClosedKind,
        point: &dyn Fn(f64) -> Point,
        base: f64,
        k: usize,
        ts: &[f64],
        log: bool,
    ) -> Vec<Option<Complex<f64>>> {
        let started = Instant::now();
        let start_system = system_of(device, &point(base));
        let spectrum = solve_modes(&start_system, k.max(1));
        self.out.solves += 1;
        let root = if k == 0 {
            spectrum.damper().and_then(|m| m.s)
        } else {
            spectrum.cable(k).and_then(|m| m.s)
        };
        let mut out = vec![None; ts.len()];
        let Some(root) = root else {
            return out;
        };
        // Each side of the base in order, every hop a short continuation.
        let mut order: Vec<usize> = (0..ts.len()).collect();
        order.sort_by(|&a, &b| ts[a].total_cmp(&ts[b]));
        let (below, above): (Vec<usize>, Vec<usize>) = order.iter().partition(|&&i| ts[i] < base);
        for side in [above, below.into_iter().rev().collect::<Vec<_>>()] {
            let (mut t, mut s) = (base, root);
            for i in side {
                match follow_curve(device, point, (t, s), ts[i], log) {
                    Some(next) => {
                        t = ts[i];
                        s = next;
                        out[i] = Some(s);
                    }
                    None => break,
                }
                self.out.solves += 1;
            }
        }
        self.out.solve_seconds += started.elapsed().as_secs_f64();
        out
    }

    /// The local maximum of ζ along the branch of mode index `k` followed from `base` that
    /// lies nearest `near`: the best sample of `ts` there, refined by golden section between
    /// its neighbours (each evaluation a continuation from that sample's root). (t*, ζ*), NaN
    /// when the branch has no interior maximum (it runs monotonically to an end of `ts`).
    #[allow(clippy::too_many_arguments)]
    pub fn followed_max(
        &mut self,
        device: ClosedKind,
        point: &dyn Fn(f64) -> Point,
        base: f64,
        k: usize,
        ts: &[f64],
        log: bool,
        near: f64,
    ) -> (f64, f64) {
        let roots = self.branch(device, point, base, k, ts, log);
        let z: Vec<f64> = roots
            .iter()
            .map(|s| s.map_or(f64::NAN, crate::roots::damping_ratio))
            .collect();
        let distance = |t: f64| {
            if log {
                (t / near).ln().abs()
            } else {
                (t - near).abs()
            }
        };
        let Some(i) = local_maxima(&z)
            .into_iter()
            .min_by(|&a, &b| distance(ts[a]).total_cmp(&distance(ts[b])))
        else {
            return (f64::NAN, f64::NAN);
        };
        let (lo, hi) = (ts[i - 1], ts[i + 1]);
        let (map, unmap) = scale(log);
        let from = (ts[i], roots[i].expect("a finite sample has its root"));
        let mut f = |u: f64| {
            let started = Instant::now();
            let s = follow_curve(device, point, from, unmap(u), log);
            self.out.solves += 1;
            self.out.solve_seconds += started.elapsed().as_secs_f64();
            s.map_or(f64::NEG_INFINITY, crate::roots::damping_ratio)
        };
        let u = golden_section_max(&mut f, map(lo.min(hi)), map(lo.max(hi)), GOLDEN_STEPS);
        let t = unmap(u);
        (t, f(u))
    }

    /// Sweeps a TMD curve (`point` at each of `x`), plots ζ of `modes` (0 the damper mode)
    /// against it, and returns its values.
    #[allow(clippy::too_many_arguments)]
    pub fn curve(
        &mut self,
        file: &str,
        figure: &str,
        caption: &str,
        x_label: &str,
        x: &[f64],
        log_x: bool,
        point: &dyn Fn(f64) -> Point,
        modes: &[usize],
    ) -> Result<CurveValues, String> {
        let points: Vec<Point> = x.iter().map(|&t| point(t)).collect();
        let top = modes.iter().copied().max().unwrap_or(1).max(1);
        let values = self.sweep(ClosedKind::Tmd, &points, top)?;
        let panel = Panel {
            file,
            figure,
            caption,
            x_label,
            log_x,
        };
        let plot = panel.plot(x, &values, modes, self.damper_name, false);
        self.plot(plot);
        Ok(values)
    }

    /// Adds a plot.
    pub fn plot(&mut self, plot: Plot) {
        self.observer.advance(1);
        self.out.plots.push(plot);
    }

    /// Adds an item: `printed` is the number as the dissertation prints it, in the unit of
    /// `quantity`.
    pub fn item(
        &mut self,
        id: impl Into<String>,
        quantity: impl Into<String>,
        source: impl Into<String>,
        printed: &str,
        computed: f64,
        note: impl Into<String>,
    ) {
        let tolerance = printed_tolerance(printed);
        self.item_within(id, quantity, source, printed, computed, tolerance, note);
    }

    /// Adds an item with a stated tolerance (a number the text gives as "about …").
    #[allow(clippy::too_many_arguments)]
    pub fn item_within(
        &mut self,
        id: impl Into<String>,
        quantity: impl Into<String>,
        source: impl Into<String>,
        printed: &str,
        computed: f64,
        tolerance: f64,
        note: impl Into<String>,
    ) {
        let published: f64 = printed.parse().expect("a printed number");
        self.out.items.push(Item {
            id: id.into(),
            quantity: quantity.into(),
            source: source.into(),
            published,
            printed: printed.to_string(),
            computed,
            tolerance,
            agrees: (computed - published).abs() <= tolerance * (1.0 + 1e-9),
            note: note.into(),
        });
    }
}

/// A parameter axis and its inverse: log for a log axis, identity otherwise.
type Scale = (fn(f64) -> f64, fn(f64) -> f64);

fn scale(log: bool) -> Scale {
    if log {
        (f64::ln, f64::exp)
    } else {
        (|x| x, |x| x)
    }
}

/// Indices of the interior local maxima of a sampled curve (above the left neighbour, not
/// below the right; a NaN sample is none).
pub fn local_maxima(y: &[f64]) -> Vec<usize> {
    (1..y.len().saturating_sub(1))
        .filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1])
        .collect()
}

/// Halvings of a crossing's bracket.
const BISECTIONS: usize = 50;

/// Hops of a continuation between two curve parameters.
const HOPS: usize = 8;

/// The root `s` at curve parameter `t` followed along the curve to `to` (NaN-free or None
/// when the branch stalls: roots collide).
fn follow_curve(
    device: ClosedKind,
    point: &dyn Fn(f64) -> Point,
    (t, s): (f64, Complex<f64>),
    to: f64,
    log: bool,
) -> Option<Complex<f64>> {
    let options = crate::roots::ContinuationOptions::default();
    let at = |u: f64| {
        if log {
            (t.ln() + u * (to.ln() - t.ln())).exp()
        } else {
            t + u * (to - t)
        }
    };
    let mut s = s;
    for h in 0..HOPS {
        let (a, b) = (at(h as f64 / HOPS as f64), at((h + 1) as f64 / HOPS as f64));
        let branch = crate::roots::follow_path(
            &system_of(device, &point(a)),
            &system_of(device, &point(b)),
            s,
            &options,
        )
        .ok()?;
        s = branch.end();
    }
    Some(s)
}

/// Golden-section steps of an item's optimum (the bracket shrinks by 0.618 each).
pub const GOLDEN_STEPS: usize = 40;

/// Cable modes every curve's sweep solves (the most any figure draws).
pub const SWEEP_MODES: usize = 7;

/// Figure panels a study draws (the progress bar's length).
pub const PLOTS: usize = 43;

/// Points per swept curve.
pub const CURVE_POINTS: usize = 121;

/// Everything `reproduce` computed.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Reproduction {
    /// The plots.
    pub plots: Vec<Plot>,
    /// The compared numbers.
    pub items: Vec<Item>,
    /// Points swept on the backend.
    pub points: u64,
    /// Seconds of sweeping.
    pub sweep_seconds: f64,
    /// Verified solves and forced responses for the items.
    pub solves: u64,
    /// Seconds of those.
    pub solve_seconds: f64,
}

/// Regenerates chapters 5, 6.5, 7 and 8 on `backend`.
pub fn reproduce(
    backend: &mut dyn SweepBackend,
    observer: &dyn StudyObserver,
) -> Result<Reproduction, String> {
    observer.stage("reproduce", PLOTS as u64);
    let mut study = Study::new(backend, observer);
    chapter5::run(&mut study)?;
    chapter7::run(&mut study)?;
    chapter8::run(&mut study)?;
    Ok(study.out)
}

/// A figure panel's names and abscissa.
pub struct Panel<'a> {
    /// File stem.
    pub file: &'a str,
    /// The dissertation's figure.
    pub figure: &'a str,
    /// What it shows.
    pub caption: &'a str,
    /// x-axis label.
    pub x_label: &'a str,
    /// Logarithmic x axis.
    pub log_x: bool,
}

impl Panel<'_> {
    /// The plot of ζ (or |S| when `freq`) of mode indices `modes` along a curve.
    pub fn plot(
        &self,
        x: &[f64],
        values: &CurveValues,
        modes: &[usize],
        damper_name: &str,
        freq: bool,
    ) -> Plot {
        Plot {
            file: self.file.into(),
            figure: self.figure.into(),
            caption: self.caption.into(),
            x_label: self.x_label.into(),
            y_label: if freq { "ω/ω0" } else { "ζ" }.into(),
            log_x: self.log_x,
            log_y: false,
            y_max: None,
            x: x.to_vec(),
            series: mode_series(values, modes, damper_name, freq),
        }
    }
}

/// The series of mode indices `modes` (0: the damper mode, named `damper_name`) from a
/// curve's ζ (or |S| when `freq`).
pub fn mode_series(
    values: &CurveValues,
    modes: &[usize],
    damper_name: &str,
    freq: bool,
) -> Vec<(String, Vec<f64>)> {
    modes
        .iter()
        .map(|&k| {
            let name = if k == 0 {
                damper_name.to_string()
            } else {
                format!("Mode {k}")
            };
            let v = if freq {
                values.freq_of(k)
            } else {
                values.zeta_of(k)
            };
            (name, v)
        })
        .collect()
}

/// The 93 m example cable of Tables 5-6 and 8-2 (taut: no axial stiffness is printed).
pub fn example_cable() -> crate::model::physical::CableProperties {
    crate::model::physical::CableProperties {
        length_m: 93.0,
        mass_per_m: 114.09,
        tension_n: 5.017e6,
        axial_stiffness_n: f64::INFINITY,
        inclination_deg: 0.0,
        diameter_m: 0.225,
    }
}

/// The lowest bare-cable frequency |S| (the cable's fundamental ω_c1/ω0).
pub fn fundamental(lambda2: f64) -> f64 {
    crate::model::bare_modes(&CableModel::from_lambda2(lambda2), 2)
        .iter()
        .map(|m| m.freq)
        .fold(f64::INFINITY, f64::min)
}
