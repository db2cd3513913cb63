//! Argument definitions. Names are a contract other tools rely on; keep them exactly.

use crate::case::rules::{
    self, DEFAULT_AIR_DENSITY, DEFAULT_CABLE_DAMPING, DEFAULT_MODES, DEFAULT_SCRUTON,
};
pub use crate::model::limits::MAX_TOP;
use crate::model::limits::{self, MAX_MODES, MAX_SWEEP_MODES, MAX_SWEEP_POINTS, Range};
use crate::model::{ClosedKind, DeviceKind, Ends, ObjectiveKind};
use crate::simulate::defaults;
pub use crate::simulate::plan::{ElementModel, ExcitationKind, LawKind};
use crate::sweep::{AxisSpec, Precision};
use clap::builder::TypedValueParser;
use clap::{Args, Parser, Subcommand, ValueEnum};

/// Design of tuned-mass (TMD-MR) and viscous dampers for bridge stay cables.
#[derive(Debug, Parser)]
#[command(name = "cabledamp", version, about, long_about = None)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Optimise a damper for a case file (default: the built-in example) and report it.
    Run(RunArgs),
    /// Complex modes (frequency, damping, label) of one cable-device configuration.
    Modes(ModesArgs),
    /// Mid-span response to a uniform harmonic load, with and without the device.
    Frf(FrfArgs),
    /// Nondimensional parameters of a physical cable: ω0, λ², sag, frequencies, required ζ.
    Cable(CableArgs),
    /// Rebuild the fabrication specification (spec.json, spec.csv, spec.md, plots) of a result.
    Spec(SpecArgs),
    /// Sweep a damper design space (GPU or CPU): best designs, design curves, optional field.
    Sweep(SweepArgs),
    /// Time-domain simulation of a design with its MR element: free decay, harmonic or white
    /// noise, passive and semi-active control laws compared on the same excitation.
    Simulate(SimulateArgs),
    /// Throughput of the sweep backends on the same seeded random designs.
    Bench(BenchArgs),
    /// Universal design charts: the best damping a TMD-MR gives a mode over mass ratio ×
    /// position for each λ², and the viscous damper's universal curve (CSV, SVG, charts.md).
    Charts(ChartsArgs),
    /// Regenerate the dissertation's parametric study (chapters 5, 6.5, 7, 8): every figure as
    /// SVG and CSV, every printed number against the computed one in report.md.
    Reproduce(ReproduceArgs),
    /// From measurement to model: the cable's tension (and bending stiffness) from its
    /// measured natural frequencies, with any installed damper in the model.
    #[command(subcommand)]
    Identify(IdentifyCommand),
}

/// `cabledamp identify`.
#[derive(Debug, Subcommand)]
pub enum IdentifyCommand {
    /// The vibration method on the exact models: T (and EI) fitted to measured frequencies by
    /// weighted least squares, beside the taut string's 4mL²(f/n)² per mode.
    Tension(TensionArgs),
    /// Modal frequencies and damping from a record (a free decay), and with --against the
    /// acceptance check of an installed damper against its design.
    Modes(IdentifyModesArgs),
    /// An MR damper's Bingham or Bouc–Wen model fitted to its test loops, per current, with
    /// the law in the current and the case's [mr] section.
    Mr(IdentifyMrArgs),
}

/// Which MR model `identify mr` fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MrFitModel {
    /// F = C0·u̇ + F_y·sgn(u̇) (+ an offset), linear least squares on the sliding samples.
    Bingham,
    /// Spencer et al. (1997), nonlinear least squares on the force history.
    BoucWen,
}

/// The law in the current `identify mr` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MrLaw {
    /// The per-current values as measured, interpolated between the currents.
    Table,
    /// A least-squares line in the current through them.
    Affine,
}

/// `cabledamp identify mr`.
#[derive(Debug, Args)]
pub struct IdentifyMrArgs {
    /// The test records: CSV files with time_s, displacement_m, force_n, optionally
    /// velocity_m_s and current_a (a new record where the current changes or the time starts
    /// again).
    #[arg(required = true)]
    pub records: Vec<std::path::PathBuf>,
    /// The model fitted.
    #[arg(long, value_enum, default_value_t = MrFitModel::Bingham)]
    pub model: MrFitModel,
    /// The coil current of each file without a current_a column, A (a comma list, one per
    /// file; held-out files take it when one is given).
    #[arg(long, value_delimiter = ',', value_parser = number_in(&limits::COIL_CURRENT_A), value_name = "A,..", allow_hyphen_values = true)]
    pub current_a: Vec<f64>,
    /// Records kept out of the fit and predicted by it (same columns; repeatable).
    #[arg(long, value_name = "FILE.csv")]
    pub holdout: Vec<std::path::PathBuf>,
    /// The law in the current: the table as measured, or affine.
    #[arg(long, value_enum, default_value_t = MrLaw::Table)]
    pub law: MrLaw,
    /// Bingham: the sliding samples are those with |u̇| above this fraction of the record's
    /// peak velocity.
    #[arg(long, default_value_t = crate::identify::mr::SLIDING_ABOVE, value_parser = number_in(&limits::SLIDING_FRACTION), value_name = "FRACTION", allow_hyphen_values = true)]
    pub sliding_above: f64,
    /// Records without velocity_m_s: the corner of the zero-phase low-pass the displacement is
    /// differentiated through, Hz (default: 20 times the loop's frequency, at most 0.2 of the
    /// sampling rate).
    #[arg(long, value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ", allow_hyphen_values = true)]
    pub velocity_cutoff_hz: Option<f64>,
    /// Write mr-fit.json, mr.toml (the [mr] section) and every record's loops (SVG) here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// How `identify modes` reads a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IdentifyMethod {
    /// A hand-pull or release record: each mode's logarithmic decay.
    FreeDecay,
    /// Ambient vibration: covariance-driven stochastic subspace identification over the
    /// model orders 2..--max-order, every channel together.
    Ssi,
}

/// What a record's channels measure (ζ and f do not depend on it; the amplitudes are in its
/// unit).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RecordQuantity {
    /// Acceleration, m/s².
    Acceleration,
    /// Velocity, m/s.
    Velocity,
    /// Displacement, m.
    Displacement,
}

impl RecordQuantity {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            RecordQuantity::Acceleration => "acceleration",
            RecordQuantity::Velocity => "velocity",
            RecordQuantity::Displacement => "displacement",
        }
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            RecordQuantity::Acceleration => "m/s²",
            RecordQuantity::Velocity => "m/s",
            RecordQuantity::Displacement => "m",
        }
    }
}

/// `cabledamp identify modes`.
#[derive(Debug, Args)]
pub struct IdentifyModesArgs {
    /// The record: a CSV with a header, the first column `time_s` (uniform sampling) unless
    /// --sampling-hz is given, then one column per channel.
    pub record: std::path::PathBuf,
    /// The method (default: free-decay where the record decays, else ssi; several --channel
    /// names: ssi).
    #[arg(long, value_enum)]
    pub method: Option<IdentifyMethod>,
    /// What the channels measure: acceleration (m/s²), velocity (m/s) or displacement (m).
    #[arg(long, value_enum, default_value_t = RecordQuantity::Acceleration)]
    pub quantity: RecordQuantity,
    /// Samples per second of a record without a time column.
    #[arg(long, value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ", allow_hyphen_values = true)]
    pub sampling_hz: Option<f64>,
    /// The band searched for modes, LO:HI in Hz (default: up to 0.4 of the sampling rate).
    #[arg(long, value_parser = parse_band, value_name = "LO:HI", allow_hyphen_values = true)]
    pub band: Option<(f64, f64)>,
    /// The most modes reported (the strongest).
    #[arg(long, default_value_t = 4, value_parser = parse_mode_count, value_name = "K")]
    pub modes: usize,
    /// SSI: the highest model order (even, 4 to 200).
    #[arg(long, default_value_t = 40, value_parser = parse_max_order, value_name = "N")]
    pub max_order: usize,
    /// Write identify.json, spectrum.svg (every channel's PSD with the modes marked), for a
    /// free decay decay.svg (peaks and fitted envelopes), for SSI stabilisation.svg, into this
    /// directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// The channels analysed, by their column names: one for a free decay (default: the
    /// first), a comma list for SSI (default: every channel that moves).
    #[arg(long, value_delimiter = ',', value_name = "NAME,..")]
    pub channel: Vec<String>,
    /// The acceptance check: a result.json of `run` whose target modes the measured ones are
    /// matched to by frequency; exit 1 when one misses the requirement or is not measured.
    #[arg(long, value_name = "RESULT.json")]
    pub against: Option<std::path::PathBuf>,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// SSI's highest model order.
fn parse_max_order(text: &str) -> Result<usize, String> {
    let n = parse_count(text, 4, 200, "model order")? as usize;
    if n % 2 == 1 {
        return Err(format!(
            "{n} is odd: model orders come in pairs (complex poles)"
        ));
    }
    Ok(n)
}

/// A band LO:HI in Hz, 0 ≤ LO < HI.
fn parse_band(text: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = text
        .split_once(':')
        .ok_or_else(|| format!("`{text}` is not LO:HI"))?;
    let (lo, hi) = (parse_finite(lo.trim())?, parse_finite(hi.trim())?);
    if !(lo >= 0.0 && hi > lo) {
        return Err(format!("{lo}:{hi} is not a band (0 ≤ LO < HI)"));
    }
    Ok((lo, hi))
}

/// What `identify tension` estimates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Estimate {
    /// The tension T.
    Tension,
    /// The flexural rigidity EI (the case's [bending] gives the ends and the first guess).
    Bending,
}

/// `cabledamp identify tension`.
#[derive(Debug, Args)]
pub struct TensionArgs {
    /// The case file: its [cable] (length_m, mass_per_m, tension_n as the first guess; for sag
    /// inclination and axial stiffness), [bending] for the ends and EI, and every installed
    /// device, fixed ([[devices]] or [device] + [design]; none for a bare cable).
    pub case: std::path::PathBuf,
    /// The measured natural frequencies, Hz (a comma list).
    #[arg(long, required = true, value_delimiter = ',', value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ,..", allow_hyphen_values = true)]
    pub frequencies_hz: Vec<f64>,
    /// The cable mode number of each frequency (default: found from their ratios).
    #[arg(long, value_delimiter = ',', value_parser = parse_mode_count, value_name = "N,..")]
    pub mode_numbers: Vec<usize>,
    /// The frequencies' standard deviations, Hz: one for all or one per frequency (default:
    /// from the residuals' scatter).
    #[arg(long, value_delimiter = ',', value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ,..", allow_hyphen_values = true)]
    pub frequency_std_hz: Vec<f64>,
    /// What to estimate: tension, or tension,bending.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "tension",
        value_name = "LIST"
    )]
    pub estimate: Vec<Estimate>,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `cabledamp reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Write the figures, CSVs and report.md here (a new or empty directory, or an earlier
    /// output of cabledamp).
    #[arg(long, value_name = "DIR", default_value = "reproduce")]
    pub out: std::path::PathBuf,
    /// Sweep backend for the curves (the compared numbers always come from the verified f64
    /// solver).
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Print one JSON document instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// `cabledamp charts`.
#[derive(Debug, Args)]
pub struct ChartsArgs {
    /// Which charts: tmd (the TMD-MR charts), viscous (the universal curves), or both
    /// (comma-separated; default both).
    #[arg(long, value_parser = device_kind_parser(), value_delimiter = ',', default_value = "tmd,viscous", value_name = "KINDS")]
    pub device: Vec<ClosedKind>,
    /// Target cable modes, comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "1,2,3",
        value_name = "LIST"
    )]
    pub modes: Vec<usize>,
    /// λ² values, comma-separated (0 to 1000).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,0.5,1,2,5,10",
        value_name = "LIST",
        allow_hyphen_values = true
    )]
    pub lambda2: Vec<f64>,
    /// Grid density: every chart axis scaled by R (1: μ 10 × r1 13 values, (ν, η) 18 × 18
    /// per cell, κ 49 values), 0.25 to 4.
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "R",
        allow_hyphen_values = true
    )]
    pub resolution: f64,
    /// Bending stiffness: every chart is the tensioned beam's (λ² 0 only).
    #[command(flatten)]
    pub bending: BendingArgs,
    /// The viscous damper's support stiffness k̄_s = k·L/T, in series with it (default: a
    /// rigid support). Its curves are solved on the CPU.
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub support_stiffness: Option<f64>,
    /// Sweep backend.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Write the charts here (a new or empty directory, or an earlier output of cabledamp).
    #[arg(long, value_name = "DIR")]
    pub out: std::path::PathBuf,
    /// Print one JSON document instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// Which backend runs a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BackendChoice {
    /// A GPU adapter when one is usable, otherwise the CPU (saying why on stderr).
    Auto,
    /// The GPU; fails when no adapter is usable.
    Gpu,
    /// The CPU (rayon).
    Cpu,
}

/// `cabledamp sweep`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Device kind: tmd (axes position, μ, ν, η, λ²) or viscous (position, ξ_v, λ²).
    #[arg(long, default_value = "tmd", value_parser = device_kind_parser(), value_name = "KIND")]
    pub device: ClosedKind,
    /// Positions r1 = x/L: a value, a:b:n or log:a:b:n, inside (0, 1).
    #[arg(long, default_value = "0.02:0.5:49", value_parser = axis_in(&limits::POSITION, position_value), value_name = "AXIS", allow_hyphen_values = true)]
    pub position: AxisSpec,
    /// TMD mass ratios μ (> 0).
    #[arg(long, default_value = "0.005:0.1:20", value_parser = axis_in(&limits::MASS_RATIO, any_value), value_name = "AXIS", allow_hyphen_values = true)]
    pub mass_ratio: AxisSpec,
    /// TMD frequency ratios ν (> 0).
    #[arg(long, default_value = "0.8:1.2:41", value_parser = axis_in(&limits::FREQ_RATIO, any_value), value_name = "AXIS", allow_hyphen_values = true)]
    pub freq_ratio: AxisSpec,
    /// TMD damping ratios η (≥ 0).
    #[arg(long, default_value = "log:0.01:1:30", value_parser = axis_in(&limits::DAMPING_RATIO, any_value), value_name = "AXIS", allow_hyphen_values = true)]
    pub damping_ratio: AxisSpec,
    /// Viscous coefficients ξ_v (≥ 0), with --device viscous.
    #[arg(long, default_value = "log:0.1:30:60", value_parser = axis_in(&limits::VISCOUS_COEF, any_value), value_name = "AXIS", allow_hyphen_values = true)]
    pub viscous_coef: AxisSpec,
    /// Irvine's λ² values (≥ 0, finite).
    #[arg(long, default_value = "0", value_parser = axis_in(&limits::LAMBDA2, any_value), value_name = "AXIS", allow_hyphen_values = true)]
    pub lambda2: AxisSpec,
    /// Bending stiffness: the cable a tensioned beam (λ² must then be 0).
    #[command(flatten)]
    pub bending: BendingArgs,
    /// A viscous damper beside the swept device on every cable, `R,XI`: its position r_v
    /// and ξ_v (docs/model.md §9's pair "TMD anywhere + viscous near the anchorage"; string or
    /// sagging cable, both backends).
    #[arg(long, value_parser = parse_dashpot, value_name = "R,XI")]
    pub dashpot: Option<crate::model::Dashpot<f64>>,
    /// The swept viscous damper's support stiffness k̄_s = k·L/T in series (--device
    /// viscous; 0 < k̄_s ≤ 1e12; without it the support is rigid).
    #[arg(long, value_parser = parse_support_stiffness, value_name = "K")]
    pub support_stiffness: Option<f64>,
    /// Cable modes N per point (at most 16).
    #[arg(long, default_value_t = DEFAULT_MODES, value_parser = parse_sweep_modes, value_name = "N")]
    pub modes: usize,
    /// Modes the objective uses, comma-separated (0 = the damper mode).
    #[arg(long, default_value = "1", value_delimiter = ',', value_name = "LIST")]
    pub target_modes: Vec<usize>,
    /// Objective: min (the smallest ζ over the target modes) or weighted (Σ w_k ζ_k, with
    /// --weights).
    #[arg(long, default_value = "min", value_parser = sweep_objective_parser(), value_name = "KIND")]
    pub objective: ObjectiveKind,
    /// Weights of the target modes for --objective weighted, comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = number_in(&limits::WEIGHT), value_name = "LIST", allow_hyphen_values = true)]
    pub weights: Vec<f64>,
    /// Backend.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Arithmetic precision, f32 or f64 (default: f32 on the GPU, f64 on the CPU).
    #[arg(long, value_parser = precision_parser(), value_name = "P")]
    pub precision: Option<Precision>,
    /// How many best points to report.
    #[arg(long, default_value_t = 16, value_parser = parse_top, value_name = "K")]
    pub top: usize,
    /// Write every point's values to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub field: Option<std::path::PathBuf>,
    /// Refuse --field above this many points.
    #[arg(long, default_value_t = 1_000_000, value_name = "N")]
    pub field_max_points: u64,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Cable models for `bench`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BenchModel {
    /// Taut cable (λ² = 0).
    Taut,
    /// Sagging cable (λ² drawn from 0.1..10).
    Sag,
    /// Tensioned beam, taut (--bending-xi and --ends; by default ξ = 100, clamped), timed
    /// beside the taut string.
    Beam,
}

impl BenchModel {
    /// The name in reports.
    pub fn name(self) -> &'static str {
        match self {
            BenchModel::Taut => "taut",
            BenchModel::Sag => "sag",
            BenchModel::Beam => "beam",
        }
    }
}

/// Benchmarked backends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BenchBackend {
    /// rayon, f64.
    Cpu,
    /// wgpu, f32 (or --precision).
    Gpu,
}

/// `cabledamp bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Points per backend.
    #[arg(long, default_value_t = 1_000_000, value_parser = parse_bench_points, value_name = "N")]
    pub points: u64,
    /// Cable modes per point.
    #[arg(long, default_value_t = DEFAULT_MODES, value_parser = parse_sweep_modes, value_name = "N")]
    pub modes: usize,
    /// Cable model.
    #[arg(long, value_enum, default_value_t = BenchModel::Taut)]
    pub model: BenchModel,
    /// The beam of --model beam.
    #[command(flatten)]
    pub bending: BendingArgs,
    /// Backends, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "cpu,gpu")]
    pub backend: Vec<BenchBackend>,
    /// GPU precision, f32 or f64.
    #[arg(long, default_value = "f32", value_parser = precision_parser(), value_name = "P")]
    pub precision: Precision,
    /// Seed of the random designs.
    #[arg(long, default_value_t = 2026)]
    pub seed: u32,
    /// Timed rounds (each runs every backend once, alternating); figures are the medians.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100), value_name = "N")]
    pub rounds: u32,
    /// Devices per cable: 1, or 2 (a TMD anywhere and a dashpot near the anchorage, timed
    /// beside one device on the CPU).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=2), value_name = "N")]
    pub devices: u32,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// What `modes` and `frf` take for `--device`: a kind their flags describe, or `none` for the
/// bare cable (other kinds are given in a `--system` file).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeviceFlag(pub Option<DeviceKind>);

impl DeviceFlag {
    /// The kinds the flags describe: a TMD, a dashpot, a spring (with a dashpot beside it).
    pub const KINDS: [DeviceKind; 3] = [DeviceKind::Tmd, DeviceKind::Viscous, DeviceKind::Spring];
}

/// `--device` by name: `none` or one of [`DeviceFlag::KINDS`].
fn device_flag_parser() -> impl clap::builder::TypedValueParser<Value = DeviceFlag> {
    let names = std::iter::once("none").chain(DeviceFlag::KINDS.map(DeviceKind::key));
    clap::builder::PossibleValuesParser::new(names.collect::<Vec<_>>())
        .map(|name| DeviceFlag(DeviceKind::from_key(&name)))
}

/// `cabledamp run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The case file (TOML); without one, the built-in example-mid-span case.
    pub case: Option<std::path::PathBuf>,
    /// Sweep backend (overrides the case's sweep.backend).
    #[arg(long, value_enum)]
    pub backend: Option<BackendChoice>,
    /// Write result.json (and the specification) into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Print one JSON document instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// Bending stiffness of the cable, shared by `modes`, `frf`, `sweep` and `bench`.
#[derive(Debug, Args)]
pub struct BendingArgs {
    /// Bending parameter ξ = L√(T/EI): the cable is a tensioned beam (5 to 1e5; with --ends,
    /// on the taut cable). Without it, a string.
    #[arg(long, value_parser = parse_bending_xi, value_name = "XI", requires = "ends", allow_hyphen_values = true)]
    pub bending_xi: Option<f64>,
    /// The beam's ends: clamped (v = v′ = 0) or hinged (v = v″ = 0), with --bending-xi.
    #[arg(long, value_parser = ends_parser(), value_name = "ENDS", requires = "bending_xi")]
    pub ends: Option<Ends>,
}

impl BendingArgs {
    /// ξ and the ends, if given.
    pub fn bending(&self) -> Option<(f64, Ends)> {
        self.bending_xi.zip(self.ends)
    }
}

/// One cable-device configuration, shared by `modes` and `frf`.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// Irvine's λ² (0 = taut cable, `inf` = inextensible).
    #[arg(long, default_value = "0", value_parser = parse_lambda2, value_name = "X|inf", allow_hyphen_values = true)]
    pub lambda2: f64,
    /// Bending stiffness.
    #[command(flatten)]
    pub bending: BendingArgs,
    /// Device position r1 = x/L, strictly between 0 and 1.
    #[arg(long, default_value_t = 0.5, value_parser = parse_position, value_name = "R1", allow_hyphen_values = true)]
    pub position: f64,
    /// Device kind: none (the bare cable), tmd, viscous, or spring (a grounded spring, with
    /// --viscous-coef a dashpot beside it).
    #[arg(long, default_value = "tmd", value_parser = device_flag_parser(), value_name = "KIND")]
    pub device: DeviceFlag,
    /// TMD mass ratio μ = M/(mL).
    #[arg(long, default_value_t = 0.05, value_parser = number_in(&limits::MASS_RATIO), value_name = "MU", allow_hyphen_values = true)]
    pub mass_ratio: f64,
    /// TMD frequency ratio ν = ω_d/ω0.
    #[arg(long, default_value_t = 1.0, value_parser = number_in(&limits::FREQ_RATIO), value_name = "NU", allow_hyphen_values = true)]
    pub freq_ratio: f64,
    /// TMD damping ratio η = C/(2Mω_d).
    #[arg(long, default_value_t = 0.1, value_parser = number_in(&limits::DAMPING_RATIO), value_name = "ETA", allow_hyphen_values = true)]
    pub damping_ratio: f64,
    /// Viscous coefficient ξ_v = C_v/(2mLω0) (required with --device viscous; with --device
    /// spring, a dashpot beside the spring).
    #[arg(long, value_parser = number_in(&limits::VISCOUS_COEF), value_name = "XI", allow_hyphen_values = true)]
    pub viscous_coef: Option<f64>,
    /// Grounded spring k̄ = k_g·L/T (with --device spring).
    #[arg(long, default_value_t = 0.0, value_parser = number_in(&limits::SPRING_STIFFNESS), value_name = "K", allow_hyphen_values = true)]
    pub spring_stiffness: f64,
}

/// `cabledamp spec`.
#[derive(Debug, Args)]
pub struct SpecArgs {
    /// A result.json written by `run --out` (or `run --json`).
    pub result: std::path::PathBuf,
    /// Directory to write the specification into.
    #[arg(long, value_name = "DIR")]
    pub out: std::path::PathBuf,
}

/// `cabledamp modes`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ModesArgs {
    /// The configuration.
    #[command(flatten)]
    pub config: ConfigArgs,
    /// A case file with a fixed configuration: its [cable] and [[devices]] (up to 4), or a
    /// result.json (its design at the nominal tension), instead of the configuration flags.
    #[arg(long, value_name = "FILE")]
    pub system: Option<std::path::PathBuf>,
    /// Number of cable modes.
    #[arg(long, default_value_t = DEFAULT_MODES, value_parser = parse_mode_count, value_name = "N")]
    pub modes: usize,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `cabledamp frf`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct FrfArgs {
    /// The configuration.
    #[command(flatten)]
    pub config: ConfigArgs,
    /// A case file with a fixed configuration: its [cable] and [[devices]] (up to 4), or a
    /// result.json (its design at the nominal tension), instead of the configuration flags
    /// (the intrinsic_damping_ratio, if given, sets the cable damping).
    #[arg(long, value_name = "FILE")]
    pub system: Option<std::path::PathBuf>,
    /// Cable damping c̄ = c/(m·ω0) (the cable's own viscous damping; ζ of mode n is c̄/(2n)).
    #[arg(long, default_value_t = DEFAULT_CABLE_DAMPING, value_parser = number_in(&limits::CABLE_DAMPING), value_name = "C", allow_hyphen_values = true)]
    pub cable_damping: f64,
    /// Write the response curve (ω/ω0, |v(L/2)| with and without the device) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub curve: Option<std::path::PathBuf>,
    /// Write the forced-response plot to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<std::path::PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `cabledamp cable`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct CableArgs {
    /// Chord length L, m.
    #[arg(long, value_parser = number_in(&limits::LENGTH_M), value_name = "M", allow_hyphen_values = true)]
    pub length_m: f64,
    /// Mass per unit length m, kg/m.
    #[arg(long, value_parser = number_in(&limits::MASS_PER_M), value_name = "KG_PER_M", allow_hyphen_values = true)]
    pub mass_per_m: f64,
    /// Chord tension T, N.
    #[arg(long, value_parser = number_in(&limits::TENSION_N), value_name = "N", allow_hyphen_values = true, required_unless_present = "horizontal_tension_n", conflicts_with = "horizontal_tension_n")]
    pub tension_n: Option<f64>,
    /// Horizontal tension component H, N (T = H/cos θ), instead of --tension-n.
    #[arg(long, value_parser = number_in(&limits::TENSION_N), value_name = "N", allow_hyphen_values = true)]
    pub horizontal_tension_n: Option<f64>,
    /// Axial stiffness EA, N.
    #[arg(long, value_parser = number_in(&limits::AXIAL_STIFFNESS_N), value_name = "N", allow_hyphen_values = true, required_unless_present = "youngs_modulus_pa", conflicts_with_all = ["youngs_modulus_pa", "area_m2"])]
    pub axial_stiffness_n: Option<f64>,
    /// Young's modulus E, Pa (with --area-m2, instead of --axial-stiffness-n).
    #[arg(long, value_parser = number_in(&limits::YOUNGS_MODULUS_PA), value_name = "PA", allow_hyphen_values = true, requires = "area_m2")]
    pub youngs_modulus_pa: Option<f64>,
    /// Steel cross-section A, m² (with --youngs-modulus-pa).
    #[arg(long, value_parser = number_in(&limits::AREA_M2), value_name = "M2", allow_hyphen_values = true, requires = "youngs_modulus_pa")]
    pub area_m2: Option<f64>,
    /// Chord inclination θ to the horizontal, degrees.
    #[arg(long, default_value_t = 0.0, value_parser = number_in(&limits::INCLINATION_DEG), value_name = "DEG", allow_hyphen_values = true)]
    pub inclination_deg: f64,
    /// Outer diameter D, m.
    #[arg(long, value_parser = number_in(&limits::DIAMETER_M), value_name = "M", allow_hyphen_values = true)]
    pub diameter_m: f64,
    /// Air density ρ_air, kg/m³.
    #[arg(long, default_value_t = DEFAULT_AIR_DENSITY, value_parser = number_in(&limits::AIR_DENSITY), value_name = "KG_PER_M3", allow_hyphen_values = true)]
    pub air_density: f64,
    /// Required Scruton number Sc = mζ/(ρ_air D²).
    #[arg(long, default_value_t = DEFAULT_SCRUTON, value_parser = number_in(&limits::SCRUTON), value_name = "SC", allow_hyphen_values = true)]
    pub scruton: f64,
    /// Number of bare-cable modes to list.
    #[arg(long, default_value_t = DEFAULT_MODES, value_parser = parse_mode_count, value_name = "N")]
    pub modes: usize,
    /// Flexural rigidity EI, N·m²: the cable is a tensioned beam (with --ends).
    #[arg(long, value_parser = number_in(&limits::FLEXURAL_RIGIDITY_N_M2), value_name = "N_M2", allow_hyphen_values = true, requires = "ends", conflicts_with = "bending_xi")]
    pub flexural_rigidity_n_m2: Option<f64>,
    /// Bending parameter ξ = L√(T/EI) instead of --flexural-rigidity-n-m2 (with --ends).
    #[arg(long, value_parser = parse_bending_xi, value_name = "XI", allow_hyphen_values = true, requires = "ends")]
    pub bending_xi: Option<f64>,
    /// The beam's ends: clamped or hinged (with --flexural-rigidity-n-m2 or --bending-xi).
    #[arg(long, value_parser = ends_parser(), value_name = "ENDS")]
    pub ends: Option<Ends>,
    /// A damper position r1 = x/L: adds ξ·a/L and the Main–Krenk estimate of the best damping
    /// a dashpot there gives each mode.
    #[arg(long, value_parser = parse_position, value_name = "R1", allow_hyphen_values = true, conflicts_with = "position_m")]
    pub position: Option<f64>,
    /// The damper position as x in m from the lower anchorage, instead of --position.
    #[arg(long, value_parser = number_in(&limits::POSITION_M), value_name = "M", allow_hyphen_values = true)]
    pub position_m: Option<f64>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `--device` of the designed kinds, by their names.
fn device_kind_parser() -> impl clap::builder::TypedValueParser<Value = ClosedKind> {
    clap::builder::PossibleValuesParser::new(ClosedKind::ALL.map(ClosedKind::key))
        .map(|name| ClosedKind::from_key(&name).expect("a possible value"))
}

/// `--objective` of a sweep: `min` is max-min damping, `weighted` weighted damping.
fn sweep_objective_parser() -> impl clap::builder::TypedValueParser<Value = ObjectiveKind> {
    clap::builder::PossibleValuesParser::new(["min", "weighted"]).map(|name| match name.as_str() {
        "min" => ObjectiveKind::MaxMinDamping,
        _ => ObjectiveKind::WeightedDamping,
    })
}

/// `--ends` by name.
fn ends_parser() -> impl clap::builder::TypedValueParser<Value = Ends> {
    clap::builder::PossibleValuesParser::new(Ends::ALL.map(Ends::name))
        .map(|name| Ends::from_name(&name).expect("a possible value"))
}

/// ξ in its range.
fn parse_bending_xi(text: &str) -> Result<f64, String> {
    rules::bending_xi(parse_finite(text)?)
}

/// `--precision` by name.
fn precision_parser() -> impl clap::builder::TypedValueParser<Value = Precision> {
    clap::builder::PossibleValuesParser::new(Precision::ALL.map(Precision::name))
        .map(|name| Precision::from_name(&name).expect("a possible value"))
}

fn parse_finite(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    rules::in_range(
        value,
        &Range {
            min: f64::MIN,
            max: f64::MAX,
            min_excluded: false,
            unit: "",
        },
    )
}

/// A number in one of the documented ranges ([`limits`]), by the shared rule.
fn number_in(range: &'static Range) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync {
    move |text| rules::in_range(parse_finite(text)?, range)
}

/// `R,XI`: a dashpot's position inside (0, 1) (10⁻⁴ from either end) and its ξ_v.
fn parse_dashpot(text: &str) -> Result<crate::model::Dashpot<f64>, String> {
    let Some((r, xi)) = text.split_once(',') else {
        return Err(format!(
            "`{text}`: expected R,XI (position and ξ_v), e.g. 0.02,1.0"
        ));
    };
    let position = parse_position(r).map_err(|e| format!("position {e}"))?;
    let coef = rules::in_range(parse_finite(xi)?, &limits::VISCOUS_COEF)
        .map_err(|e| format!("ξ_v {e}"))?;
    Ok(crate::model::Dashpot { position, coef })
}

/// A support stiffness k̄_s = k·L/T in (0, 1e12].
fn parse_support_stiffness(text: &str) -> Result<f64, String> {
    let k = parse_finite(text)?;
    if k > 0.0 && k <= super::charts::MAX_SUPPORT_STIFFNESS {
        Ok(k)
    } else {
        Err(format!(
            "{k} is not a support stiffness k·L/T in (0, {:e}]",
            super::charts::MAX_SUPPORT_STIFFNESS
        ))
    }
}

/// A position strictly inside (0, 1), at least 10⁻⁴ from either end.
fn parse_position(text: &str) -> Result<f64, String> {
    rules::position(parse_finite(text)?)
}

/// λ² ≥ 0 or `inf`.
fn parse_lambda2(text: &str) -> Result<f64, String> {
    match text.trim().to_ascii_lowercase().as_str() {
        "inf" | "infinity" => Ok(f64::INFINITY),
        _ => rules::lambda2(parse_finite(text)?, true),
    }
}

fn parse_count(text: &str, min: u64, max: u64, what: &str) -> Result<u64, String> {
    let value: u64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number in {min}..={max}"))?;
    rules::count(value, min, max, what)
}

/// A mode count of the verified solver.
fn parse_mode_count(text: &str) -> Result<usize, String> {
    parse_count(text, 1, MAX_MODES as u64, "cable modes").map(|n| n as usize)
}

/// A sweep's mode count.
fn parse_sweep_modes(text: &str) -> Result<usize, String> {
    parse_count(
        text,
        1,
        MAX_SWEEP_MODES as u64,
        "the sweep kernels hold at most this many modes",
    )
    .map(|n| n as usize)
}

/// Top-k size.
fn parse_top(text: &str) -> Result<usize, String> {
    parse_count(text, 1, MAX_TOP as u64, "best points reported").map(|n| n as usize)
}

/// Benchmark size (written as a whole number or like 1e8).
fn parse_bench_points(text: &str) -> Result<u64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !(value >= 1.0 && value <= MAX_SWEEP_POINTS as f64) || value.fract() != 0.0 {
        return Err(format!(
            "{} is not a whole number in 1..={MAX_SWEEP_POINTS} (points per sweep)",
            rules::show(value)
        ));
    }
    Ok(value as u64)
}

/// An axis whose values lie in `range` (the bounds of a range axis are checked; its values
/// lie between them). Its count is checked by [`AxisSpec::parse`] before any is made.
fn axis_in(
    range: &'static Range,
    rule: fn(f64) -> Result<f64, String>,
) -> impl Fn(&str) -> Result<AxisSpec, String> + Clone + Send + Sync {
    move |text| {
        let axis = AxisSpec::parse(text).map_err(|e| e.0)?;
        let (lo, hi) = axis.ends();
        for v in [lo, hi] {
            rule(v).and_then(|v| rules::in_range(v, range))?;
        }
        Ok(axis)
    }
}

fn any_value(v: f64) -> Result<f64, String> {
    Ok(v)
}

fn position_value(v: f64) -> Result<f64, String> {
    rules::position(v)
}

/// One name of `--control`'s list (spaces around it allowed).
fn parse_law(text: &str) -> Result<LawKind, String> {
    LawKind::from_str(text.trim(), false).map_err(|_| {
        let names: Vec<&str> = LawKind::value_variants().iter().map(|l| l.name()).collect();
        format!("`{}` is not a law ({})", text.trim(), names.join(", "))
    })
}

/// `cabledamp simulate`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// A case file with a fixed design, or a result.json of `run`.
    pub input: std::path::PathBuf,
    /// The cable of a whole-bridge result, by its id.
    #[arg(long, value_name = "ID")]
    pub cable: Option<String>,
    /// The MR element's model (default: the case's [mr], else the design's dashpot).
    #[arg(long, value_enum)]
    pub mr_model: Option<ElementModel>,
    /// An [mr] section in a file of its own (the mr.toml `identify mr` writes), instead of the
    /// case's.
    #[arg(long, value_name = "MR.toml")]
    pub mr: Option<std::path::PathBuf>,
    /// Bingham yield force F_y at --current-a (1 A without it), N; F_y is proportional to the
    /// current.
    #[arg(long, value_parser = number_in(&limits::MR_YIELD_FORCE_N), value_name = "N", allow_hyphen_values = true)]
    pub yield_force_n: Option<f64>,
    /// Bingham C0 (or the viscous element's C), N·s/m.
    #[arg(long, value_parser = number_in(&limits::MR_COEF_N_S_PER_M), value_name = "C", allow_hyphen_values = true)]
    pub mr_c0_n_s_per_m: Option<f64>,
    /// Coil current of the passive law, A (default: the case's first current level, else 0).
    #[arg(long, value_parser = number_in(&limits::COIL_CURRENT_A), value_name = "A", allow_hyphen_values = true)]
    pub current_a: Option<f64>,
    /// Control laws, a comma list of passive, passive-off, passive-on, adaptive, clipped-lqg,
    /// lyapunov and active (the ideal actuator: the bound semi-active control is measured
    /// against); several, each once, are a comparison on the same excitation and seed.
    #[arg(
        long,
        value_parser = parse_law,
        value_delimiter = ',',
        default_value = "passive",
        value_name = "LAWS"
    )]
    pub control: Vec<LawKind>,
    /// The excitation.
    #[arg(long, value_enum, default_value_t = ExcitationKind::FreeDecay)]
    pub excitation: ExcitationKind,
    /// Free decay: the cable mode released (default: the lowest target mode; at most --shapes).
    #[arg(long, value_parser = parse_mode_count, value_name = "N")]
    pub mode: Option<usize>,
    /// Free decay: the antinode amplitude, m (default: the design amplitude; at most 0.1 of the
    /// span, and a motion above 0.01 of it gets a warning).
    #[arg(long, value_parser = number_in(&limits::DESIGN_AMPLITUDE_M), value_name = "M", allow_hyphen_values = true)]
    pub amplitude_m: Option<f64>,
    /// Free decay: the mode it starts on, the linear design's or the element's damped
    /// nonlinear mode (a friction or Bouc–Wen element alone on the cable, mode 1, passive).
    #[arg(long, value_enum, default_value_t = crate::simulate::Release::LinearMode)]
    pub release: crate::simulate::Release,
    /// Harmonic: the force amplitude; white noise: its RMS, N.
    #[arg(long, default_value_t = defaults::FORCE_N, value_parser = number_in(&limits::LOAD_FORCE_N), value_name = "N", allow_hyphen_values = true)]
    pub force_n: f64,
    /// Harmonic: the frequency, Hz (default: the mode's); white noise: the band, Hz
    /// (default: 4× the highest target mode's frequency).
    #[arg(long, value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ", allow_hyphen_values = true)]
    pub frequency_hz: Option<f64>,
    /// Where a point load acts, m from the lower anchorage (harmonic: without it, a uniform
    /// load; white noise: default 0.3·L).
    #[arg(long, value_parser = number_in(&limits::POSITION_M), value_name = "M", allow_hyphen_values = true)]
    pub load_position_m: Option<f64>,
    /// Stepped sine: the first frequency, Hz (default 0.8× the mode's).
    #[arg(long, value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ", allow_hyphen_values = true)]
    pub from_hz: Option<f64>,
    /// Stepped sine: the last frequency, Hz (default 1.2× the mode's).
    #[arg(long, value_parser = number_in(&limits::FREQUENCY_HZ), value_name = "HZ", allow_hyphen_values = true)]
    pub to_hz: Option<f64>,
    /// Stepped sine: the number of frequencies.
    #[arg(long, default_value_t = defaults::STEPS, value_parser = parse_steps, value_name = "N")]
    pub steps: usize,
    /// Simulated time, s (at least one output sample, at most 3600 s and 10⁶ samples; with
    /// --out at most 2·10⁶ samples of histories over all runs).
    #[arg(long, default_value_t = 20.0, value_parser = number_in(&limits::DURATION_S), value_name = "S", allow_hyphen_values = true)]
    pub duration_s: f64,
    /// Sines of the Galerkin model (with the static shapes of the point forces).
    #[arg(long, default_value_t = 20, value_parser = parse_shapes, value_name = "N")]
    pub shapes: usize,
    /// ζ of the bare cable's first mode (mass-proportional damping), 0 … 0.2.
    #[arg(long, default_value_t = defaults::CABLE_DAMPING_RATIO, value_parser = number_in(&limits::INTRINSIC_DAMPING_RATIO), value_name = "Z", allow_hyphen_values = true)]
    pub cable_damping_ratio: f64,
    /// The LQR's force weight R, m/N (cost ∫ cable energy + R·f²; default 0.03·L/T).
    #[arg(long, value_parser = number_in(&limits::LQR_WEIGHT), value_name = "R", allow_hyphen_values = true)]
    pub lqr_weight: Option<f64>,
    /// White noise seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run a batch: every combination of --amplitudes-m (free decay), --forces-n (harmonic,
    /// white noise), --currents-a and --seeds (white noise) with each law, on all cores.
    #[arg(long)]
    pub batch: bool,
    /// Batch: free-decay antinode amplitudes, m (a comma list; default --amplitude-m).
    #[arg(long, value_delimiter = ',', value_parser = number_in(&limits::DESIGN_AMPLITUDE_M), value_name = "M,..", allow_hyphen_values = true)]
    pub amplitudes_m: Vec<f64>,
    /// Batch: load amplitudes (harmonic) or RMS forces (white noise), N (default --force-n).
    #[arg(long, value_delimiter = ',', value_parser = number_in(&limits::LOAD_FORCE_N), value_name = "N,..", allow_hyphen_values = true)]
    pub forces_n: Vec<f64>,
    /// Batch: coil currents, A: the passive law's current and the semi-active laws' on-current
    /// (default --current-a).
    #[arg(long, value_delimiter = ',', value_parser = number_in(&limits::COIL_CURRENT_A), value_name = "A,..", allow_hyphen_values = true)]
    pub currents_a: Vec<f64>,
    /// Batch: white-noise seeds (default --seed).
    #[arg(long, value_delimiter = ',', value_name = "S,..")]
    pub seeds: Vec<u64>,
    /// Write simulate.json, time histories (CSV) and plots into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
    /// No progress messages.
    #[arg(long)]
    pub quiet: bool,
}

/// A stepped sine's frequency count.
fn parse_steps(text: &str) -> Result<usize, String> {
    parse_count(text, 2, 1000, "frequencies").map(|n| n as usize)
}

/// The Galerkin model's sine count.
fn parse_shapes(text: &str) -> Result<usize, String> {
    parse_count(text, 2, limits::MAX_SIM_SHAPES as u64, "Galerkin sines").map(|n| n as usize)
}
