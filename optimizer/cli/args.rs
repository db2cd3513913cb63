//! Argument definitions. Names are a contract other tools rely on; keep them exactly.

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
    /// Complex modes (frequency, damping, label) of one cable-device configuration.
    Modes(ModesArgs),
    /// Nondimensional parameters of a physical cable: ω0, λ², sag, frequencies, required ζ.
    Cable(CableArgs),
}

/// Device kinds on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DeviceKind {
    /// No device (bare cable).
    None,
    /// Tuned mass damper with an MR (viscous) element.
    Tmd,
    /// Viscous dashpot to ground.
    Viscous,
    /// Grounded spring in parallel with a dashpot.
    Spring,
}

/// `cabledamp modes`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ModesArgs {
    /// Irvine's λ² (0 = taut cable, `inf` = inextensible).
    #[arg(long, default_value = "0", value_parser = parse_lambda2, value_name = "X|inf")]
    pub lambda2: f64,
    /// Device position r1 = x/L, strictly between 0 and 1.
    #[arg(long, default_value_t = 0.5, value_parser = parse_position, value_name = "R1")]
    pub position: f64,
    /// Device kind.
    #[arg(long, value_enum, default_value_t = DeviceKind::Tmd)]
    pub device: DeviceKind,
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
    /// Number of cable modes.
    #[arg(long, default_value_t = 5, value_parser = parse_mode_count, value_name = "N")]
    pub modes: usize,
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
