//! Argument definitions. Names are a contract other tools rely on; keep them exactly.

use crate::model::{DeviceKind, ObjectiveKind};
use crate::sweep::{AxisSpec, MAX_MODES as MAX_SWEEP_MODES, Precision};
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
    /// Throughput of the sweep backends on the same seeded random designs.
    Bench(BenchArgs),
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
    pub device: DeviceKind,
    /// Positions r1 = x/L: a value, a:b:n or log:a:b:n, inside (0, 1).
    #[arg(long, default_value = "0.02:0.5:49", value_parser = parse_position_axis, value_name = "AXIS", allow_hyphen_values = true)]
    pub position: AxisSpec,
    /// TMD mass ratios μ (> 0).
    #[arg(long, default_value = "0.005:0.1:20", value_parser = parse_positive_axis, value_name = "AXIS", allow_hyphen_values = true)]
    pub mass_ratio: AxisSpec,
    /// TMD frequency ratios ν (> 0).
    #[arg(long, default_value = "0.8:1.2:41", value_parser = parse_positive_axis, value_name = "AXIS", allow_hyphen_values = true)]
    pub freq_ratio: AxisSpec,
    /// TMD damping ratios η (≥ 0).
    #[arg(long, default_value = "log:0.01:1:30", value_parser = parse_non_negative_axis, value_name = "AXIS", allow_hyphen_values = true)]
    pub damping_ratio: AxisSpec,
    /// Viscous coefficients ξ_v (≥ 0), with --device viscous.
    #[arg(long, default_value = "log:0.1:30:60", value_parser = parse_non_negative_axis, value_name = "AXIS", allow_hyphen_values = true)]
    pub viscous_coef: AxisSpec,
    /// Irvine's λ² values (≥ 0, finite).
    #[arg(long, default_value = "0", value_parser = parse_non_negative_axis, value_name = "AXIS", allow_hyphen_values = true)]
    pub lambda2: AxisSpec,
    /// Cable modes N per point (at most 16).
    #[arg(long, default_value_t = 5, value_parser = parse_sweep_modes, value_name = "N")]
    pub modes: usize,
    /// Modes the objective uses, comma-separated (0 = the damper mode).
    #[arg(long, default_value = "1", value_delimiter = ',', value_name = "LIST")]
    pub target_modes: Vec<usize>,
    /// Objective: min (the smallest ζ over the target modes) or weighted (Σ w_k ζ_k, with
    /// --weights).
    #[arg(long, default_value = "min", value_parser = sweep_objective_parser(), value_name = "KIND")]
    pub objective: ObjectiveKind,
    /// Weights of the target modes for --objective weighted, comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = parse_non_negative, value_name = "LIST")]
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
    #[arg(long, default_value_t = 5, value_parser = parse_sweep_modes, value_name = "N")]
    pub modes: usize,
    /// Cable model.
    #[arg(long, value_enum, default_value_t = BenchModel::Taut)]
    pub model: BenchModel,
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
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The devices `modes` and `frf` configure (a bare cable and a spring-dashpot besides the
/// designed kinds).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ConfigDevice {
    /// No device (bare cable).
    None,
    /// Tuned mass damper with an MR (viscous) element.
    Tmd,
    /// Viscous dashpot to ground.
    Viscous,
    /// Grounded spring in parallel with a dashpot.
    Spring,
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

/// One cable-device configuration, shared by `modes` and `frf`.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// Irvine's λ² (0 = taut cable, `inf` = inextensible).
    #[arg(long, default_value = "0", value_parser = parse_lambda2, value_name = "X|inf")]
    pub lambda2: f64,
    /// Device position r1 = x/L, strictly between 0 and 1.
    #[arg(long, default_value_t = 0.5, value_parser = parse_position, value_name = "R1")]
    pub position: f64,
    /// Device kind.
    #[arg(long, value_enum, default_value_t = ConfigDevice::Tmd)]
    pub device: ConfigDevice,
    /// TMD mass ratio μ = M/(mL).
    #[arg(long, default_value_t = 0.05, value_parser = parse_non_negative, value_name = "MU")]
    pub mass_ratio: f64,
    /// TMD frequency ratio ν = ω_d/ω0.
    #[arg(long, default_value_t = 1.0, value_parser = parse_positive, value_name = "NU")]
    pub freq_ratio: f64,
    /// TMD damping ratio η = C/(2Mω_d).
    #[arg(long, default_value_t = 0.1, value_parser = parse_non_negative, value_name = "ETA")]
    pub damping_ratio: f64,
    /// Viscous coefficient ξ_v = C_v/(2mLω0) (required with --device viscous or spring).
    #[arg(long, value_parser = parse_non_negative, value_name = "XI")]
    pub viscous_coef: Option<f64>,
    /// Grounded spring k̄ = k_g·L/T (with --device spring).
    #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative, value_name = "K")]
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
    /// Number of cable modes.
    #[arg(long, default_value_t = 5, value_parser = parse_mode_count, value_name = "N")]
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
    /// Cable damping c̄ = c/(m·ω0) (the cable's own viscous damping; ζ of mode n is c̄/(2n)).
    #[arg(long, default_value_t = 0.01, value_parser = parse_positive, value_name = "C")]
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
    #[arg(long, value_parser = parse_positive, value_name = "M")]
    pub length_m: f64,
    /// Mass per unit length m, kg/m.
    #[arg(long, value_parser = parse_positive, value_name = "KG_PER_M")]
    pub mass_per_m: f64,
    /// Chord tension T, N.
    #[arg(long, value_parser = parse_positive, value_name = "N", required_unless_present = "horizontal_tension_n", conflicts_with = "horizontal_tension_n")]
    pub tension_n: Option<f64>,
    /// Horizontal tension component H, N (T = H/cos θ), instead of --tension-n.
    #[arg(long, value_parser = parse_positive, value_name = "N")]
    pub horizontal_tension_n: Option<f64>,
    /// Axial stiffness EA, N.
    #[arg(long, value_parser = parse_positive, value_name = "N", required_unless_present = "youngs_modulus_pa", conflicts_with_all = ["youngs_modulus_pa", "area_m2"])]
    pub axial_stiffness_n: Option<f64>,
    /// Young's modulus E, Pa (with --area-m2, instead of --axial-stiffness-n).
    #[arg(long, value_parser = parse_positive, value_name = "PA", requires = "area_m2")]
    pub youngs_modulus_pa: Option<f64>,
    /// Steel cross-section A, m² (with --youngs-modulus-pa).
    #[arg(long, value_parser = parse_positive, value_name = "M2", requires = "youngs_modulus_pa")]
    pub area_m2: Option<f64>,
    /// Chord inclination θ to the horizontal, degrees.
    #[arg(long, default_value_t = 0.0, value_parser = parse_inclination, value_name = "DEG")]
    pub inclination_deg: f64,
    /// Outer diameter D, m.
    #[arg(long, value_parser = parse_positive, value_name = "M")]
    pub diameter_m: f64,
    /// Air density ρ_air, kg/m³.
    #[arg(long, default_value_t = 1.225, value_parser = parse_positive, value_name = "KG_PER_M3")]
    pub air_density: f64,
    /// Required Scruton number Sc = mζ/(ρ_air D²).
    #[arg(long, default_value_t = 10.0, value_parser = parse_positive, value_name = "SC")]
    pub scruton: f64,
    /// Number of bare-cable modes to list.
    #[arg(long, default_value_t = 5, value_parser = parse_mode_count, value_name = "N")]
    pub modes: usize,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `--device` of the designed kinds, by their names.
fn device_kind_parser() -> impl clap::builder::TypedValueParser<Value = DeviceKind> {
    clap::builder::PossibleValuesParser::new(DeviceKind::ALL.map(DeviceKind::key))
        .map(|name| DeviceKind::from_key(&name).expect("a possible value"))
}

/// `--objective` of a sweep: `min` is max-min damping, `weighted` weighted damping.
fn sweep_objective_parser() -> impl clap::builder::TypedValueParser<Value = ObjectiveKind> {
    clap::builder::PossibleValuesParser::new(["min", "weighted"]).map(|name| match name.as_str() {
        "min" => ObjectiveKind::MaxMinDamping,
        _ => ObjectiveKind::WeightedDamping,
    })
}

/// `--precision` by name.
fn precision_parser() -> impl clap::builder::TypedValueParser<Value = Precision> {
    clap::builder::PossibleValuesParser::new(Precision::ALL.map(Precision::name))
        .map(|name| Precision::from_name(&name).expect("a possible value"))
}

/// The largest number of cable modes any command accepts.
pub const MAX_MODES: usize = 64;

fn parse_finite(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !value.is_finite() {
        return Err(format!("{text} is not a finite number"));
    }
    Ok(value)
}

/// A finite number ≥ 0.
pub fn parse_non_negative(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value < 0.0 {
        return Err(format!("{value} is negative; it must be ≥ 0"));
    }
    Ok(value)
}

/// A finite number > 0.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value <= 0.0 {
        return Err(format!("{value} must be > 0"));
    }
    Ok(value)
}

/// A position strictly inside (0, 1).
pub fn parse_position(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value <= 0.0 || value >= 1.0 {
        return Err(format!(
            "{value} is outside (0, 1); the position is x/L strictly between the anchorages"
        ));
    }
    Ok(value)
}

/// λ² ≥ 0 or `inf`.
pub fn parse_lambda2(text: &str) -> Result<f64, String> {
    match text.trim().to_ascii_lowercase().as_str() {
        "inf" | "infinity" => Ok(f64::INFINITY),
        _ => parse_non_negative(text),
    }
}

/// An inclination in [0, 90) degrees.
pub fn parse_inclination(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if !(0.0..90.0).contains(&value) {
        return Err(format!("{value} is outside [0, 90) degrees"));
    }
    Ok(value)
}

/// A mode count in 1..=MAX_MODES.
pub fn parse_mode_count(text: &str) -> Result<usize, String> {
    let value: usize = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number"))?;
    if value == 0 || value > MAX_MODES {
        return Err(format!("{value} is outside 1..={MAX_MODES}"));
    }
    Ok(value)
}

fn parse_axis_with(
    text: &str,
    check: impl Fn(f64) -> Result<(), String>,
) -> Result<AxisSpec, String> {
    let axis = AxisSpec::parse(text).map_err(|e| e.0)?;
    for v in axis.values() {
        check(v)?;
    }
    Ok(axis)
}

/// An axis of positions inside (0, 1).
pub fn parse_position_axis(text: &str) -> Result<AxisSpec, String> {
    parse_axis_with(text, |v| {
        if v > 0.0 && v < 1.0 {
            Ok(())
        } else {
            Err(format!("{v} is outside (0, 1)"))
        }
    })
}

/// An axis of values > 0.
pub fn parse_positive_axis(text: &str) -> Result<AxisSpec, String> {
    parse_axis_with(text, |v| {
        if v > 0.0 {
            Ok(())
        } else {
            Err(format!("{v} must be > 0"))
        }
    })
}

/// An axis of values ≥ 0.
pub fn parse_non_negative_axis(text: &str) -> Result<AxisSpec, String> {
    parse_axis_with(text, |v| {
        if v >= 0.0 {
            Ok(())
        } else {
            Err(format!("{v} is negative"))
        }
    })
}

/// Sweep mode count 1..=MAX_MODES.
pub fn parse_sweep_modes(text: &str) -> Result<usize, String> {
    let value: usize = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number"))?;
    if value == 0 || value > MAX_SWEEP_MODES {
        return Err(format!(
            "{value} is outside 1..={MAX_SWEEP_MODES} (the sweep kernels hold at most {MAX_SWEEP_MODES} modes)"
        ));
    }
    Ok(value)
}

/// Top-k size 1..=1024.
pub fn parse_top(text: &str) -> Result<usize, String> {
    let value: usize = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number"))?;
    if value == 0 || value > 1024 {
        return Err(format!("{value} is outside 1..=1024"));
    }
    Ok(value)
}

/// Benchmark size 1..=u32::MAX.
pub fn parse_bench_points(text: &str) -> Result<u64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !(value >= 1.0 && value <= u32::MAX as f64) || value.fract() != 0.0 {
        return Err(format!("{value} is not a whole number in 1..={}", u32::MAX));
    }
    Ok(value as u64)
}
