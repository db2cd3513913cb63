//! The documented limits of the computation: how many modes the solvers hold, how large a
//! sweep or a set of scenarios may be, and the range of every physical and nondimensional
//! input. `case::rules` checks flags and case files against them before anything is
//! computed or allocated; docs/limits.md lists them.

/// Most cable modes the verified solver is asked for (`modes`, `cable`, `frf`).
pub const MAX_MODES: usize = 64;
/// Most cable modes a sweep evaluates per point (the sweep kernels' arrays hold this many).
pub const MAX_SWEEP_MODES: usize = 16;
/// Most values of one sweep axis.
pub const MAX_AXIS_VALUES: usize = 100_000;
/// Most points of one sweep: the GPU numbers points with 32 bits, and at the CPU's ~10⁶
/// points/s this is about an hour and a quarter.
pub const MAX_SWEEP_POINTS: u64 = u32::MAX as u64;
/// Most tension scenarios of a case.
pub const MAX_SCENARIOS: usize = 101;
/// Most cables of a whole-bridge case.
pub const MAX_CABLES: usize = 1000;

/// An inclusive range of accepted values, with the unit messages print.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Smallest value accepted.
    pub min: f64,
    /// Largest value accepted.
    pub max: f64,
    /// Whether `min` itself is excluded (a strict lower bound).
    pub min_excluded: bool,
    /// The unit ("" for nondimensional).
    pub unit: &'static str,
}

/// [min, max].
pub const fn closed(min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        min,
        max,
        min_excluded: false,
        unit,
    }
}

/// (min, max].
pub const fn above(min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        min,
        max,
        min_excluded: true,
        unit,
    }
}

/// Device position r1 = x/L: at least 10⁻⁴ from either anchorage.
pub const POSITION: Range = closed(1e-4, 1.0 - 1e-4, "");
/// Device position along the chord from the lower anchorage, m (then checked as r1 = x/L).
pub const POSITION_M: Range = above(0.0, 1e4, "m");
/// TMD mass ratio μ = M/(mL). A massless TMD is no device: give none.
pub const MASS_RATIO: Range = closed(1e-6, 100.0, "");
/// TMD frequency ratio ν = ω_d/ω0.
pub const FREQ_RATIO: Range = closed(1e-3, 100.0, "");
/// TMD damping ratio η = C/(2Mω_d) (0: an undamped TMD; 10⁴: the mass practically rigid).
pub const DAMPING_RATIO: Range = closed(0.0, 1e4, "");
/// Grounded dashpot coefficient ξ_v = C/(2mLω0).
pub const VISCOUS_COEF: Range = closed(0.0, 1e4, "");
/// Grounded spring k̄ = kL/T (10⁶ pins the cable at the device).
pub const SPRING_STIFFNESS: Range = closed(0.0, 1e6, "");
/// Irvine's λ² of a finite cable (`inf`, the inextensible cable, is accepted where said).
/// The bare cable's mode-1 ζ from intrinsic (mass-proportional) damping.
pub const INTRINSIC_DAMPING_RATIO: Range = closed(0.0, 0.2, "");
/// Irvine's λ².
pub const LAMBDA2: Range = closed(0.0, 1e6, "");
/// Bending parameter ξ = L√(T/EI) of a tensioned beam: below 5 the stay is a beam more than a
/// cable; the formulas are tested up to 10⁵ (above 5000 bending moves frequencies by < 0.1 %).
pub const BENDING_XI: Range = closed(5.0, 1e5, "");
/// Flexural rigidity EI of a cable, N·m² (then checked as ξ).
pub const FLEXURAL_RIGIDITY_N_M2: Range = above(0.0, 1e12, "N·m²");
/// Bending is modelled on the taut cable: a physical cable's λ² (which follows from its data)
/// is neglected up to this, and refused above it.
pub const MAX_LAMBDA2_WITH_BENDING: f64 = 0.1;
/// Objective weights.
pub const WEIGHT: Range = above(0.0, 1e6, "");
/// Cable chord length, m.
pub const LENGTH_M: Range = closed(0.1, 1e4, "m");
/// Cable mass per length, kg/m.
pub const MASS_PER_M: Range = closed(1e-3, 1e5, "kg/m");
/// Chord (or horizontal) tension, N.
pub const TENSION_N: Range = closed(1.0, 1e10, "N");
/// Axial stiffness EA, N.
pub const AXIAL_STIFFNESS_N: Range = closed(1.0, 1e13, "N");
/// Young's modulus, Pa.
pub const YOUNGS_MODULUS_PA: Range = closed(1e6, 1e13, "Pa");
/// Steel area, m².
pub const AREA_M2: Range = closed(1e-8, 10.0, "m²");
/// Outer diameter, m.
pub const DIAMETER_M: Range = closed(1e-3, 10.0, "m");
/// Chord inclination to the horizontal, degrees (below 90).
pub const INCLINATION_DEG: Range = closed(0.0, 89.9, "°");
/// Air density, kg/m³.
pub const AIR_DENSITY: Range = closed(0.01, 100.0, "kg/m³");
/// Required Scruton number.
pub const SCRUTON: Range = above(0.0, 1e4, "");
/// A stroke limit, m.
pub const MAX_STROKE_M: Range = above(0.0, 100.0, "m");
/// A damper force limit, N.
pub const MAX_FORCE_N: Range = above(0.0, 1e9, "N");
/// Irvine's theory (a flat, parabolic profile) holds up to this sag-to-length ratio d/L.
pub const MAX_SAG_RATIO: f64 = 0.125;
/// A nondimensional cable's ω0, rad/s.
pub const OMEGA0_RAD_S: Range = above(0.0, 1e6, "rad/s");
/// Tension factor of a scenario.
pub const TENSION_FACTOR: Range = closed(0.1, 10.0, "");
/// Design amplitude of the specification's loads, m.
pub const DESIGN_AMPLITUDE_M: Range = above(0.0, 100.0, "m");
/// Passive part C0 of the MR element, N·s/m.
pub const MR_PASSIVE_N_S_PER_M: Range = closed(0.0, 1e9, "N·s/m");
/// An MR element's viscous coefficient (C, C0), N·s/m.
pub const MR_COEF_N_S_PER_M: Range = closed(0.0, 1e9, "N·s/m");
/// An MR element's coefficient's rise per ampere, N·s/(m·A).
pub const MR_COEF_PER_A: Range = closed(0.0, 1e9, "N·s/(m·A)");
/// An MR element's yield force, N.
pub const MR_YIELD_FORCE_N: Range = closed(0.0, 1e8, "N");
/// An MR element's yield force's rise per ampere, N/A.
pub const MR_YIELD_FORCE_PER_A: Range = closed(0.0, 1e8, "N/A");
/// A coil current, A.
pub const COIL_CURRENT_A: Range = closed(0.0, 100.0, "A");
/// Most current levels of an MR element (the amplitude study's curves).
pub const MAX_CURRENT_LEVELS: usize = 16;
/// Most rows of an MR element's current table.
pub const MAX_MR_TABLE_ROWS: usize = 1000;
/// The Bouc–Wen element's force scale.
pub const MR_FORCE_SCALE: Range = above(0.0, 1e6, "");
/// A Bouc–Wen element's α, N/m.
pub const BW_ALPHA_N_PER_M: Range = closed(0.0, 1e15, "N/m");
/// A Bouc–Wen coefficient's change per ampere (α in N/(m·A), c0 and c1 in N·s/(m·A)); the law
/// must stay positive up to its largest current.
pub const BW_SLOPE_PER_A: Range = closed(-1e12, 1e12, "per A");
/// A Bouc–Wen element's k0 or k1, N/m.
pub const BW_STIFFNESS_N_PER_M: Range = closed(0.0, 1e12, "N/m");
/// Bouc–Wen γ and β, m⁻ⁿ (γ ≥ |β| and γ + β > 0 are checked beside).
pub const BW_GAMMA_BETA: Range = closed(-1e30, 1e30, "m⁻ⁿ");
/// Bouc–Wen A.
pub const BW_A: Range = above(0.0, 1e12, "");
/// Bouc–Wen exponent n.
pub const BW_EXPONENT: Range = closed(1.0, 10.0, "");
/// The coil filter's rate η, 1/s.
pub const BW_FILTER_RATE_PER_S: Range = above(0.0, 1e6, "1/s");
/// The peak stroke velocity an MR law was fitted to, m/s.
pub const FITTED_VELOCITY_M_S: Range = above(0.0, 1e3, "m/s");
/// The sliding samples of a Bingham fit, a fraction of the peak velocity.
pub const SLIDING_FRACTION: Range = closed(0.0, 0.95, "");
/// The Bouc–Wen element's command volts per ampere.
pub const VOLTS_PER_A: Range = above(0.0, 1e3, "V/A");
/// A simulation's load amplitude (RMS for white noise), N.
pub const LOAD_FORCE_N: Range = closed(0.0, 1e8, "N");
/// A frequency, Hz.
pub const FREQUENCY_HZ: Range = above(0.0, 1e4, "Hz");
/// A simulation's duration, s.
pub const DURATION_S: Range = above(0.0, 3600.0, "s");
/// Most sines of the time-domain Galerkin model.
pub const MAX_SIM_SHAPES: usize = 200;
/// The LQR's force weight, m/N.
pub const LQR_WEIGHT: Range = above(0.0, 1e6, "m/N");
/// Most output samples of one simulation.
pub const MAX_SIM_SAMPLES: f64 = 1e6;
/// The largest free-decay release amplitude of `simulate`, as a fraction of the span.
pub const MAX_SIM_AMPLITUDE_PER_LENGTH: f64 = 0.1;
/// A simulated motion above this fraction of the span gets a warning: the small-displacement
/// model (no change of the tension with the motion) no longer holds.
pub const SMALL_DISPLACEMENT_PER_LENGTH: f64 = 0.01;
/// Most samples of time histories one `simulate --out` keeps (runs × samples): about 56 bytes
/// each in memory and 120 in the history CSVs.
pub const MAX_SIM_HISTORY_SAMPLES: f64 = 2e6;
/// Most runs (combinations × laws) one `simulate --batch` makes.
pub const MAX_SIM_BATCH_RUNS: usize = 10_000;
/// Cable damping c̄ = c/(mω0) of the forced response.
pub const CABLE_DAMPING: Range = above(0.0, 10.0, "");
/// Physical damping coefficient of a design, N·s/m.
pub const DAMPING_N_S_PER_M: Range = closed(0.0, 1e12, "N·s/m");
/// Physical TMD mass, kg.
pub const MASS_KG: Range = above(0.0, 1e9, "kg");
/// Physical TMD spring rate, N/m.
pub const STIFFNESS_N_PER_M: Range = above(0.0, 1e15, "N/m");

impl Range {
    /// Whether `value` lies in the range (NaN never does).
    pub fn contains(&self, value: f64) -> bool {
        let above_min = if self.min_excluded {
            value > self.min
        } else {
            value >= self.min
        };
        above_min && value <= self.max
    }
}

// The inputs below were defined beside their readers; every input limit lives here.

/// A tuned inerter's inertance ratio b/(mL).
pub const INERTANCE_RATIO: Range = closed(1e-6, 1e4, "");
/// A device list's spring rate where it must be positive (a TMD's, a support's), N/m.
pub const POSITIVE_N_PER_M: Range = above(0.0, 1e12, "N/m");
/// A device list's spring rate that may be negative (a parallel or lone spring), N/m.
pub const SIGNED_N_PER_M: Range = closed(-1e12, 1e12, "N/m");
/// The same, nondimensional (k·L/T).
pub const SIGNED_STIFFNESS: Range = closed(-1e9, 1e9, "");
/// A positive spring rate, nondimensional (k·L/T).
pub const POSITIVE_STIFFNESS: Range = above(0.0, 1e9, "");

/// Most candidates a case may ask for.
pub const MAX_CANDIDATES: usize = 64;

/// Most trust-region iterations per candidate.
pub const MAX_ITERATIONS: usize = 10_000;

/// The largest number of best points a sweep reports.
pub const MAX_TOP: usize = 1024;

/// Most λ² values one run charts.
pub const MAX_CHART_LAMBDA2: usize = 12;

/// Largest λ² charted.
pub const MAX_CHART_LAMBDA2_VALUE: f64 = 1000.0;

/// Most TMD cells one run refines (each is a trust-region refinement and verified solves).
pub const MAX_CHART_CELLS: u64 = 20_000;

/// Most sweep points of one run's TMD charts.
pub const MAX_CHART_POINTS: u64 = 20_000_000;

/// The stiffest `--support-stiffness` (k·L/T): the curves are the rigid support's there
/// (1e9 already gives docs/model.md §8's 0.5051), and far above it the impedance's k̄ + 2π²ξS
/// loses ξ to rounding (1e308 left every optimum unverified and the asymptote NaN).
pub const MAX_SUPPORT_STIFFNESS: f64 = 1e12;

/// Largest design grid (points × scenarios) the sweep stage evaluates.
pub const MAX_SWEEP_EVALUATIONS: u64 = 20_000_000;

/// Largest grid (points × scenarios) a several-device sweep evaluates.
pub const MAX_LIST_EVALUATIONS: u64 = 2_000_000;

/// Devices closer than this (in units of L) to each other or to an end are refused.
pub const MIN_DEVICE_SPACING: f64 = 1e-6;

/// At most this many devices on one cable.
pub const MAX_DEVICES: usize = 4;

/// At most this many elements in one network (a real device has a handful).
pub const MAX_NETWORK_ELEMENTS: usize = 16;

/// Groups nest at most this deep.
pub const MAX_NETWORK_DEPTH: usize = 8;

/// N and D have at most this degree (each inerter or spring adds one).
pub const MAX_NETWORK_DEGREE: usize = 8;

/// Most integrator steps (accepted and rejected) of one run.
pub const MAX_SIM_STEPS: f64 = 2e7;

/// Input files (case files, cable lists, results) larger than this are refused: nothing the
/// program reads is near it, and a device file (/dev/zero) would otherwise be read forever.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;
