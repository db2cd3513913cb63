//! Everything the host and the WGSL must agree on, owned by Rust: constants, the layouts of
//! the buffers' structs (each declared once and emitted as WGSL), and the polynomial
//! coefficients of the hand-written transcendental functions. [`sweep_source`] and
//! [`merge_source`] assemble the generated prelude with the files under `shaders/`.

use super::super::backend::Precision;
use super::super::grid::{
    AXES, SLOT_DAMPING, SLOT_FREQ_RATIO, SLOT_LAMBDA2, SLOT_MASS_RATIO, SLOT_POSITION,
};
use super::super::job::{
    PCG_BASE_SHIFT, PCG_INCREMENT, PCG_MULTIPLIER, PCG_OUTPUT_MULTIPLIER, PCG_OUTPUT_SHIFT,
    PCG_SELECT_SHIFT, SCALE_BITS,
};
use super::super::point::{
    CANDIDATE_KNOWN_DIST2, CANDIDATE_MAX_ITER, DUPLICATE_TOLS, FAR_FIELD_APART, FAR_FIELD_LEFT_OF,
    HEAVY_DAMPING, LIGHT_DAMPING, MAX_EXTRA, MAX_MODES, MIN_ROOT_FRACTION, MIN_ROOT_NORM2, NO_SLOT,
    PAIR_NEWTON_ITER, PAIR_NODE, REAL_AXIS_TOL, REAL_SEED_MIN_MODULUS, REAL_SEED_NUDGE,
    RETRY_OFFSET, SCAN_DUPLICATE_TOLS2, SCAN_HI, SCAN_LO, SCAN_LO_MIN, SCAN_MAX_ITER, SCAN_SAMPLES,
    STATUS_FAILED, STATUS_MISSING, STATUS_OK, ZERO_MULT_BEAM, ZERO_MULT_SAG, ZERO_MULT_TAUT,
    point_options,
};
use super::schedule::{MODEL_BEAM, MODEL_MIXED, MODEL_SAG, MODEL_TAUT};
use crate::model::beam;
use crate::model::device::FAR_FIELD_LINEAR_BELOW;
use crate::model::math::{
    self, EXP_UNDERFLOW, EXPM1_SERIES_BELOW, LN2_F32, LN2_F64, PIO2_F32, PIO2_F64,
};
use std::fmt::Write;

/// Invocations per workgroup.
pub const WORKGROUP_SIZE: u32 = 64;
/// Consecutive invocations take runs this far apart (load balance; see `run_of`).
pub const SPREAD: u32 = 64;
/// Lists one merge invocation folds into one.
pub const MERGE_GROUP: u32 = 16;
/// Index marking an empty top-k entry.
pub const NO_INDEX: u32 = u32::MAX;
/// `Params::sampling` for a grid.
pub const SAMPLING_GRID: u32 = 0;
/// `Params::sampling` for seeded random points.
pub const SAMPLING_RANDOM: u32 = 1;
/// `Params::device` for a TMD.
pub const DEVICE_TMD: u32 = 0;
/// `Params::device` for a viscous dashpot.
pub const DEVICE_VISCOUS: u32 = 1;
/// The `ENDS` override where every bending cable of a job is clamped.
pub const ENDS_CLAMPED: u32 = 0;
/// … every one hinged.
pub const ENDS_HINGED: u32 = 1;
/// … both kinds, or no bending cable: read per point.
pub const ENDS_MIXED: u32 = 2;
/// Bindings of the sweep kernel (group 0).
pub const BINDING_PARAMS: u32 = 0;
/// See [`BINDING_PARAMS`].
pub const BINDING_AXIS_VALUES: u32 = 1;
/// See [`BINDING_PARAMS`].
pub const BINDING_BARE: u32 = 2;
/// See [`BINDING_PARAMS`].
pub const BINDING_TOP: u32 = 3;
/// See [`BINDING_PARAMS`].
pub const BINDING_AXIS_MAX: u32 = 4;
/// See [`BINDING_PARAMS`].
pub const BINDING_COUNTERS: u32 = 5;
/// See [`BINDING_PARAMS`].
pub const BINDING_FIELD: u32 = 6;
/// See [`BINDING_PARAMS`].
pub const BINDING_DEFERRED: u32 = 7;
/// Bindings of the merge kernel (group 0).
pub const BINDING_MERGE_IN: u32 = 0;
/// See [`BINDING_MERGE_IN`].
pub const BINDING_MERGE_OUT: u32 = 1;
/// See [`BINDING_MERGE_IN`].
pub const BINDING_MERGE_PARAMS: u32 = 2;
/// Counter of all failed points.
pub const COUNTER_FAILED: usize = 0;
/// Counters of failed points by status, from here: `COUNTER_BY_STATUS + status −
/// STATUS_FAILED`.
pub const COUNTER_BY_STATUS: usize = 1;
/// Counters: [all failures, failures by status − STATUS_FAILED …], at CUT_BASE the
/// invocations of the first and of the deferred pass whose loops the driver cut short, then
/// one deferred-point count per segment from DEFER_BASE on.
pub const CUT_BASE: usize = 2 + STATUS_MISSING as usize;
/// A field row: the objective, …
pub const FIELD_OBJECTIVE: usize = 0;
/// … the status, …
pub const FIELD_STATUS: usize = 1;
/// … the mask of modes with values, …
pub const FIELD_VALID: usize = 2;
/// … then (ζ, |S|) for mode indices 0..=N from here.
pub const FIELD_MODES: usize = 3;
/// The sign bit of an f32 (the ordered-integer encoding of the axis maxima).
pub const F32_SIGN_BIT: u32 = 0x8000_0000;
/// See [`CUT_BASE`].
pub const DEFER_BASE: usize = CUT_BASE + 2;
/// Status of a point the first GPU pass leaves to the second (never leaves the device).
pub const STATUS_DEFER: u32 = 0xdefe;

/// Declares a `#[repr(C)]` Pod struct and its WGSL twin from one field list.
macro_rules! shared_struct {
    ($(#[$meta:meta])* $name:ident { $($(#[$fmeta:meta])* $field:ident : $rty:ty => $wty:expr),* $(,)? }) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $name {
            $($(#[$fmeta])* pub $field: $rty,)*
        }
        impl $name {
            /// The WGSL declaration of this struct.
            pub fn wgsl() -> String {
                let mut s = format!("struct {} {{\n", stringify!($name));
                $( s.push_str(&format!("    {}: {},\n", stringify!($field), $wty)); )*
                s.push_str("}\n");
                s
            }
        }
    };
}

shared_struct! {
    /// Per-chunk parameters of the sweep kernel (a read-only storage buffer).
    Params {
        /// First flat index of the chunk.
        chunk_start: u32 => "u32",
        /// Points in the chunk.
        chunk_count: u32 => "u32",
        /// Consecutive points each invocation solves.
        points_per_thread: u32 => "u32",
        /// Invocations with work.
        threads: u32 => "u32",
        /// Invocations per row of a 2-D dispatch.
        threads_per_row: u32 => "u32",
        /// Seed of random sampling.
        seed: u32 => "u32",
        /// First top-k list this dispatch writes (dispatches of one chunk share the buffer).
        top_base: u32 => "u32",
        /// First field row this dispatch writes (and start of its deferred-point queue).
        field_base: u32 => "u32",
        /// Segment number (its deferred count is counters[DEFER_BASE + segment]).
        segment: u32 => "u32",
        /// First entry of the deferred-point queue this deferred-pass dispatch takes.
        deferred_start: u32 => "u32",
        /// Deferred points each invocation of the deferred pass solves.
        deferred_per_thread: u32 => "u32",
        /// Iterations of the loop-limit probe (2; a runtime value so no compiler unrolls it).
        probe: u32 => "u32",
        /// Values per slot.
        counts: [u32; AXES] => format!("array<u32, {AXES}>"),
        /// Offset of each slot in the axis-value and axis-max buffers.
        offsets: [u32; AXES] => format!("array<u32, {AXES}>"),
        /// Padding.
        pad1: [u32; 2] => "array<u32, 2>",
        /// Objective weights per mode index (0 = damper mode).
        weights: [f32; MAX_MODES + 1] => format!("array<f32, {}>", MAX_MODES + 1),
        /// Padding.
        pad2: [u32; 3] => "array<u32, 3>",
    }
}

shared_struct! {
    /// One entry of a top-k list.
    TopEntry {
        /// Objective (−∞ for an empty entry).
        objective: f32 => "f32",
        /// Flat point index (NO_INDEX for an empty entry).
        index: u32 => "u32",
    }
}

shared_struct! {
    /// Parameters of one merge pass.
    MergeParams {
        /// Lists in the input.
        lists: u32 => "u32",
        /// Invocations per row of a 2-D dispatch.
        threads_per_row: u32 => "u32",
        /// Padding.
        pad0: [u32; 2] => "array<u32, 2>",
    }
}

const _: () =
    assert!(std::mem::size_of::<Params>() == 48 + 4 * (2 * AXES + 2) + 4 * (MAX_MODES + 1 + 3));
const _: () = assert!(std::mem::size_of::<Params>().is_multiple_of(16));
const _: () = assert!(std::mem::size_of::<TopEntry>() == 8);
const _: () = assert!(std::mem::size_of::<MergeParams>() == 16);

/// What a compiled kernel is specialised for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct KernelConfig {
    /// f32 or f64 arithmetic.
    pub precision: Precision,
    /// Cable modes N.
    pub modes: usize,
    /// Entries per top-k list.
    pub top_k: usize,
    /// Whether any cable is a tensioned beam: the beam's functions are compiled in only
    /// then (they triple the kernel's compile time on a software driver).
    pub beams: bool,
}

impl KernelConfig {
    /// Reals per point in the field buffer: objective, status, valid mask, then (ζ, |S|) for
    /// mode indices 0..=N (from [`FIELD_MODES`]).
    pub fn field_stride(&self) -> usize {
        FIELD_MODES + 2 * (self.modes + 1)
    }
    /// Reals per first-slot cable in the bare buffer: N + 1 frequencies, then c1, c2, the
    /// beam's ξ (0: not a beam), its clamped flag, the dashpot beside the device (a
    /// present flag, its position and ξ), and the viscous damper's support stiffness k̄_s
    /// (0: rigid).
    pub fn bare_stride(&self) -> usize {
        self.bare_c1() + 8
    }
    /// Where a λ² value's sag weight c1 sits in its bare-buffer entry (c2 follows).
    pub fn bare_c1(&self) -> usize {
        self.modes + 1
    }
    /// Root slots of a point solve with `modes` cable modes: the damper root, N + 1 cable
    /// roots and the extra heavily damped ones.
    pub fn slots_for(modes: usize) -> usize {
        modes + 2 + MAX_EXTRA
    }
    /// Bytes of one real.
    pub fn real_bytes(&self) -> usize {
        match self.precision {
            Precision::F32 => 4,
            Precision::F64 => 8,
        }
    }
}

/// A number as a WGSL abstract-float literal with full f64 precision.
fn lit(x: f64) -> String {
    let s = format!("{x:e}");
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}

/// Horner form `c0 + x*(c1 + x*(...))` of a polynomial with f64 coefficients.
fn horner(var: &str, coefficients: &[f64]) -> String {
    let mut expr = lit(*coefficients.last().unwrap());
    for &c in coefficients.iter().rev().skip(1) {
        expr = format!("{} + {var} * ({expr})", lit(c));
    }
    expr
}

/// The math constants and polynomials of `shaders/real.wgsl` for a precision (the same
/// degrees and constants as [`crate::model::math`]).
pub fn math_prelude(precision: Precision) -> String {
    let is_f64 = precision == Precision::F64;
    let (deg_exp, deg_expm1, deg_sin, deg_cos) = math::degrees(is_f64);
    let (ln2_hi, ln2_lo) = if is_f64 { LN2_F64 } else { LN2_F32 };
    let (p1, p2, p3) = if is_f64 { PIO2_F64 } else { PIO2_F32 };
    let exp_c: Vec<f64> = (0..=deg_exp).map(math::inv_factorial).collect();
    let expm1_c: Vec<f64> = (1..=deg_expm1).map(math::inv_factorial).collect();
    let sin_c: Vec<f64> = (0..=(deg_sin - 1) / 2)
        .map(|i| math::inv_factorial(2 * i + 1) * if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let cos_c: Vec<f64> = (0..=deg_cos / 2)
        .map(|i| math::inv_factorial(2 * i) * if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let mut s = String::new();
    let _ = writeln!(s, "const LN2_HI: real = {};", lit(ln2_hi));
    let _ = writeln!(s, "const LN2_LO: real = {};", lit(ln2_lo));
    let _ = writeln!(s, "const LOG2E: real = {};", lit(std::f64::consts::LOG2_E));
    let _ = writeln!(
        s,
        "const TWO_OVER_PI: real = {};",
        lit(std::f64::consts::FRAC_2_PI)
    );
    let _ = writeln!(s, "const PIO2_1: real = {};", lit(p1));
    let _ = writeln!(s, "const PIO2_2: real = {};", lit(p2));
    let _ = writeln!(s, "const PIO2_3: real = {};", lit(p3));
    let _ = writeln!(
        s,
        "const EXPM1_SERIES_BELOW: real = {};",
        lit(EXPM1_SERIES_BELOW)
    );
    let _ = writeln!(s, "const EXP_UNDERFLOW: real = {};", lit(EXP_UNDERFLOW));
    for (name, coefficients) in [
        ("poly_exp", &exp_c),
        ("poly_expm1_series", &expm1_c),
        ("poly_sin", &sin_c),
        ("poly_cos", &cos_c),
    ] {
        let _ = writeln!(
            s,
            "fn {name}(x: real) -> real {{\n    return {};\n}}",
            horner("x", coefficients)
        );
    }
    s
}

/// A constant of the generated prelude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Constant {
    /// A `u32`.
    U32(u32),
    /// A `real` (f32 or f64, the kernel's precision).
    Real(f64),
}

/// Every constant the kernels share with the host, by name: counts, codes, sentinels,
/// offsets, and the point solver's tolerances and thresholds. The WGSL under `shaders/`
/// writes no number of its own beyond the formulas' coefficients (a test checks).
pub fn shared_constants(config: &KernelConfig) -> Vec<(&'static str, Constant)> {
    use Constant::{Real, U32};
    let real_max = match config.precision {
        Precision::F32 => f32::MAX as f64,
        Precision::F64 => f64::MAX,
    };
    let options = point_options::<f64>();
    let tol = match config.precision {
        Precision::F32 => point_options::<f32>().tol as f64,
        Precision::F64 => options.tol,
    };
    let (cauchy_below, cauchy_nodes, series_below, series_terms) = match config.precision {
        Precision::F32 => (
            beam::cauchy_below::<f32>() as f64,
            beam::cauchy_nodes::<f32>(),
            beam::series_below::<f32>() as f64,
            beam::series_terms::<f32>(),
        ),
        Precision::F64 => (
            beam::cauchy_below::<f64>(),
            beam::cauchy_nodes::<f64>(),
            beam::series_below::<f64>(),
            beam::series_terms::<f64>(),
        ),
    };
    let u = |x: usize| U32(x as u32);
    vec![
        ("WORKGROUP_SIZE", U32(WORKGROUP_SIZE)),
        ("BINDING_PARAMS", U32(BINDING_PARAMS)),
        ("BINDING_AXIS_VALUES", U32(BINDING_AXIS_VALUES)),
        ("BINDING_BARE", U32(BINDING_BARE)),
        ("BINDING_TOP", U32(BINDING_TOP)),
        ("BINDING_AXIS_MAX", U32(BINDING_AXIS_MAX)),
        ("BINDING_COUNTERS", U32(BINDING_COUNTERS)),
        ("BINDING_FIELD", U32(BINDING_FIELD)),
        ("BINDING_DEFERRED", U32(BINDING_DEFERRED)),
        ("BINDING_MERGE_IN", U32(BINDING_MERGE_IN)),
        ("BINDING_MERGE_OUT", U32(BINDING_MERGE_OUT)),
        ("BINDING_MERGE_PARAMS", U32(BINDING_MERGE_PARAMS)),
        ("AXES", u(AXES)),
        ("MODES", u(config.modes)),
        ("MODE_VALUES", u(config.modes + 1)),
        ("MAX_EXTRA", u(MAX_EXTRA)),
        ("SLOTS", u(KernelConfig::slots_for(config.modes))),
        ("TOP_K", u(config.top_k)),
        ("MERGE_GROUP", U32(MERGE_GROUP)),
        ("SPREAD", U32(SPREAD)),
        ("NO_INDEX", U32(NO_INDEX)),
        ("NO_SLOT", U32(NO_SLOT)),
        ("SAMPLING_GRID", U32(SAMPLING_GRID)),
        ("DEVICE_TMD", U32(DEVICE_TMD)),
        ("ENDS_CLAMPED", U32(ENDS_CLAMPED)),
        ("ENDS_HINGED", U32(ENDS_HINGED)),
        ("ENDS_MIXED", U32(ENDS_MIXED)),
        ("SLOT_LAMBDA2", u(SLOT_LAMBDA2)),
        ("SLOT_POSITION", u(SLOT_POSITION)),
        ("SLOT_MASS_RATIO", u(SLOT_MASS_RATIO)),
        ("SLOT_FREQ_RATIO", u(SLOT_FREQ_RATIO)),
        ("SLOT_DAMPING", u(SLOT_DAMPING)),
        ("PCG_MULTIPLIER", U32(PCG_MULTIPLIER)),
        ("PCG_INCREMENT", U32(PCG_INCREMENT)),
        ("PCG_SELECT_SHIFT", U32(PCG_SELECT_SHIFT)),
        ("PCG_BASE_SHIFT", U32(PCG_BASE_SHIFT)),
        ("PCG_OUTPUT_MULTIPLIER", U32(PCG_OUTPUT_MULTIPLIER)),
        ("PCG_OUTPUT_SHIFT", U32(PCG_OUTPUT_SHIFT)),
        ("SCALE_BITS", U32(SCALE_BITS)),
        ("STATUS_OK", U32(STATUS_OK)),
        ("STATUS_FAILED", U32(STATUS_FAILED)),
        ("STATUS_MISSING", U32(STATUS_MISSING)),
        ("STATUS_DEFER", U32(STATUS_DEFER)),
        ("COUNTER_FAILED", u(COUNTER_FAILED)),
        ("COUNTER_BY_STATUS", u(COUNTER_BY_STATUS)),
        ("CUT_BASE", u(CUT_BASE)),
        ("DEFER_BASE", u(DEFER_BASE)),
        ("BARE_STRIDE", u(config.bare_stride())),
        ("BARE_C1", u(config.bare_c1())),
        ("BARE_C2", u(config.bare_c1() + 1)),
        ("BARE_BENDING", u(config.bare_c1() + 2)),
        ("BARE_CLAMPED", u(config.bare_c1() + 3)),
        ("BARE_DASHPOT", u(config.bare_c1() + 4)),
        ("BARE_SUPPORT", u(config.bare_c1() + 7)),
        ("MODEL_TAUT", U32(MODEL_TAUT)),
        ("MODEL_SAG", U32(MODEL_SAG)),
        ("MODEL_MIXED", U32(MODEL_MIXED)),
        ("MODEL_BEAM", U32(MODEL_BEAM)),
        ("BEAM_SERIES_TERMS", U32(series_terms)),
        ("BEAM_SERIES_BELOW", Real(series_below)),
        ("BEAM_CAUCHY_BELOW", Real(cauchy_below)),
        ("BEAM_CAUCHY_NODES", U32(cauchy_nodes)),
        ("FIELD_STRIDE", u(config.field_stride())),
        ("FIELD_OBJECTIVE", u(FIELD_OBJECTIVE)),
        ("FIELD_STATUS", u(FIELD_STATUS)),
        ("FIELD_VALID", u(FIELD_VALID)),
        ("FIELD_MODES", u(FIELD_MODES)),
        ("F32_SIGN_BIT", U32(F32_SIGN_BIT)),
        ("F32_NEG_INF_BITS", U32(f32::NEG_INFINITY.to_bits())),
        ("REAL_AXIS_TOL", Real(REAL_AXIS_TOL)),
        ("HEAVY_DAMPING", Real(HEAVY_DAMPING)),
        ("LIGHT_DAMPING", Real(LIGHT_DAMPING)),
        ("FAR_FIELD_APART", Real(FAR_FIELD_APART)),
        ("FAR_FIELD_LEFT_OF", Real(FAR_FIELD_LEFT_OF)),
        ("FAR_FIELD_LINEAR_BELOW", Real(FAR_FIELD_LINEAR_BELOW)),
        ("MIN_ROOT_NORM2", Real(MIN_ROOT_NORM2)),
        ("MIN_ROOT_FRACTION", Real(MIN_ROOT_FRACTION)),
        ("DUPLICATE_TOLS", Real(DUPLICATE_TOLS)),
        ("REAL_SEED_NUDGE", Real(REAL_SEED_NUDGE)),
        ("REAL_SEED_MIN_MODULUS", Real(REAL_SEED_MIN_MODULUS)),
        ("RETRY_OFFSET", Real(RETRY_OFFSET)),
        ("PAIR_NODE", Real(PAIR_NODE)),
        ("PAIR_NEWTON_ITER", U32(PAIR_NEWTON_ITER)),
        ("CANDIDATE_KNOWN_DIST2", Real(CANDIDATE_KNOWN_DIST2)),
        ("CANDIDATE_MAX_ITER", U32(CANDIDATE_MAX_ITER)),
        ("SCAN_SAMPLES", U32(SCAN_SAMPLES)),
        ("SCAN_LO", Real(SCAN_LO)),
        ("SCAN_LO_MIN", Real(SCAN_LO_MIN)),
        ("SCAN_HI", Real(SCAN_HI)),
        ("SCAN_MAX_ITER", U32(SCAN_MAX_ITER)),
        ("SCAN_DUPLICATE_TOLS2", Real(SCAN_DUPLICATE_TOLS2)),
        ("ZERO_MULT_TAUT", Real(ZERO_MULT_TAUT as f64)),
        ("ZERO_MULT_SAG", Real(ZERO_MULT_SAG as f64)),
        ("ZERO_MULT_BEAM", Real(ZERO_MULT_BEAM as f64)),
        ("NEWTON_MAX_ITER", U32(options.max_iter)),
        ("NEWTON_TOL", Real(tol)),
        ("NEWTON_MAX_STEP", Real(options.max_step)),
        ("PI", Real(std::f64::consts::PI)),
        ("REAL_MAX", Real(real_max)),
    ]
}

/// The generated prelude of every kernel for one configuration.
pub fn prelude(config: &KernelConfig) -> String {
    let real = match config.precision {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
    };
    let mut s = String::from(
        "// Generated by optimizer/sweep/gpu/prelude.rs for one sweep configuration: do not edit.\n",
    );
    let _ = writeln!(s, "alias real = {real};");
    let _ = writeln!(s, "const BEAMS: bool = {};", config.beams);
    for (name, value) in shared_constants(config) {
        let _ = match value {
            Constant::U32(v) => writeln!(s, "const {name}: u32 = {v}u;"),
            Constant::Real(v) => writeln!(s, "const {name}: real = {};", lit(v)),
        };
    }
    s.push_str(&math_prelude(config.precision));
    s.push_str(&Params::wgsl());
    s.push_str(&TopEntry::wgsl());
    s.push_str(&MergeParams::wgsl());
    s
}

/// The kernel sources under `shaders/`, by file name, in the order they are joined.
pub const SHADERS: [(&str, &str); 7] = [
    ("real.wgsl", include_str!("../../../shaders/real.wgsl")),
    (
        "complex.wgsl",
        include_str!("../../../shaders/complex.wgsl"),
    ),
    ("beam.wgsl", include_str!("../../../shaders/beam.wgsl")),
    (
        "characteristic.wgsl",
        include_str!("../../../shaders/characteristic.wgsl"),
    ),
    ("point.wgsl", include_str!("../../../shaders/point.wgsl")),
    ("sweep.wgsl", include_str!("../../../shaders/sweep.wgsl")),
    (
        "topk_merge.wgsl",
        include_str!("../../../shaders/topk_merge.wgsl"),
    ),
];

/// In place of `shaders/beam.wgsl` where no cable bends (`is_beam` is then constant false
/// and nothing calls it).
const NO_BEAM_TERMS: &str = "// No cable of this kernel bends (BEAMS is false): never called.
fn beam_terms(s: cx, r1: real, xi: real, clamped: bool) -> Terms {
    return taut_terms(s, r1);
}
fn beam_terms_unguarded(s: cx, r1: real, xi: real, clamped: bool) -> Terms {
    return taut_terms(s, r1);
}
fn beam_degenerate(s: cx, xi: real) -> bool {
    return false;
}
";

/// The sweep kernel's full source.
pub fn sweep_source(config: &KernelConfig) -> String {
    let mut parts = vec![prelude(config)];
    for (name, source) in &SHADERS[..6] {
        parts.push(if *name == "beam.wgsl" && !config.beams {
            NO_BEAM_TERMS.to_string()
        } else {
            source.to_string()
        });
    }
    parts.join("\n")
}

/// The top-k merge kernel's full source.
pub fn merge_source(config: &KernelConfig) -> String {
    [prelude(config).as_str(), SHADERS[6].1].join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses and validates a WGSL module with naga (no GPU needed).
    fn validate(source: &str, f64: bool) {
        let module = match naga::front::wgsl::parse_str(source) {
            Ok(m) => m,
            Err(e) => panic!("WGSL parse error:\n{}", e.emit_to_string(source)),
        };
        let mut caps = naga::valid::Capabilities::default();
        if f64 {
            caps |= naga::valid::Capabilities::FLOAT64;
        }
        let mut validator = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps);
        if let Err(e) = validator.validate(&module) {
            panic!("WGSL validation error:\n{}", e.emit_to_string(source));
        }
    }

    #[test]
    fn every_kernel_parses_and_validates_in_both_precisions() {
        for precision in [Precision::F32, Precision::F64] {
            for modes in [1, 5, MAX_MODES] {
                for top_k in [1, 16] {
                    for beams in [false, true] {
                        let config = KernelConfig {
                            precision,
                            modes,
                            top_k,
                            beams,
                        };
                        validate(&sweep_source(&config), precision == Precision::F64);
                        validate(&merge_source(&config), precision == Precision::F64);
                    }
                }
            }
        }
    }

    #[test]
    fn generated_struct_layouts_match_the_host_structs() {
        // naga computes the WGSL layout; it must equal the Rust size of each struct.
        let config = KernelConfig {
            precision: Precision::F32,
            modes: 5,
            top_k: 16,
            beams: true,
        };
        let source = sweep_source(&config);
        let module = naga::front::wgsl::parse_str(&source).unwrap();
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        for (handle, ty) in module.types.iter() {
            let expected = match ty.name.as_deref() {
                Some("Params") => std::mem::size_of::<Params>(),
                Some("TopEntry") => std::mem::size_of::<TopEntry>(),
                Some("MergeParams") => std::mem::size_of::<MergeParams>(),
                _ => continue,
            };
            assert_eq!(layouter[handle].size as usize, expected, "{:?}", ty.name);
        }
    }

    #[test]
    fn the_shaders_write_no_number_of_their_own() {
        // Every count, code, offset, tolerance and threshold comes from the prelude; what is
        // left are the coefficients of the formulas (½, 2, 3, 4 and 12 of (S)'s derivative,
        // the 3! of the beam's series)
        // and small structural indices (a 3-candidate array, quadrant bits).
        let allowed = [
            "0", "0u", "0.0", "1", "1u", "1.0", "2", "2u", "2.0", "3", "3u", "3.0", "4.0", "0.5",
            "6.0", "12.0",
        ];
        let number = regex_lite_numbers;
        for (name, source) in SHADERS {
            for (line_no, line) in source.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                for n in number(code) {
                    assert!(
                        allowed.contains(&n.as_str()),
                        "shaders/{name}:{}: `{n}` is not from the prelude: {line}",
                        line_no + 1
                    );
                }
            }
        }
    }

    /// The numeric literals of a line of WGSL (not parts of identifiers).
    fn regex_lite_numbers(code: &str) -> Vec<String> {
        let bytes = code.as_bytes();
        let mut out = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i] as char;
            let prev = if i > 0 { bytes[i - 1] as char } else { ' ' };
            if c.is_ascii_digit() && !(prev.is_ascii_alphanumeric() || prev == '_' || prev == '.') {
                let start = i;
                while i < bytes.len()
                    && ((bytes[i] as char).is_ascii_alphanumeric()
                        || bytes[i] == b'.'
                        || (bytes[i] == b'-' && bytes[i - 1] == b'e'))
                {
                    i += 1;
                }
                out.push(code[start..i].to_string());
            } else {
                i += 1;
            }
        }
        out
    }

    #[test]
    fn generated_polynomials_are_the_math_module_ones() {
        // Each generated polynomial's coefficients, read back from the WGSL text, are the
        // Taylor coefficients model::math evaluates (1/k!, alternating for sin and cos), to
        // the last bit, in both precisions; and so are the reduction constants.
        for precision in [Precision::F32, Precision::F64] {
            let is_f64 = precision == Precision::F64;
            let text = math_prelude(precision);
            let coefficients = |name: &str| -> Vec<f64> {
                let start = text.find(&format!("fn {name}(")).expect("generated");
                let body = &text[start..];
                let body = &body[body.find("return").unwrap()..body.find(';').unwrap()];
                body.split([' ', '(', ')', '*', '+'])
                    .filter_map(|t| t.parse::<f64>().ok())
                    .collect()
            };
            let (exp, expm1, sin, cos) = math::degrees(is_f64);
            let taylor = |ks: &mut dyn Iterator<Item = usize>, alternate: bool| -> Vec<f64> {
                ks.enumerate()
                    .map(|(i, k)| {
                        let sign = if alternate && i % 2 == 1 { -1.0 } else { 1.0 };
                        sign * math::inv_factorial(k)
                    })
                    .collect()
            };
            assert_eq!(coefficients("poly_exp"), taylor(&mut (0..=exp), false));
            assert_eq!(
                coefficients("poly_expm1_series"),
                taylor(&mut (1..=expm1), false)
            );
            assert_eq!(
                coefficients("poly_sin"),
                taylor(
                    &mut (0..=sin)
                        .step_by(2)
                        .map(|k| k + 1)
                        .take_while(|&k| k <= sin),
                    true
                )
            );
            assert_eq!(
                coefficients("poly_cos"),
                taylor(&mut (0..=cos).step_by(2), true)
            );
            let constant = |name: &str| -> f64 {
                let line = text
                    .lines()
                    .find(|l| l.starts_with(&format!("const {name}:")))
                    .expect("generated");
                line.rsplit('=')
                    .next()
                    .unwrap()
                    .trim()
                    .trim_end_matches(';')
                    .parse()
                    .unwrap()
            };
            let ln2 = if is_f64 { LN2_F64 } else { LN2_F32 };
            assert_eq!((constant("LN2_HI"), constant("LN2_LO")), ln2);
            let pio2 = if is_f64 { PIO2_F64 } else { PIO2_F32 };
            assert_eq!(
                (constant("PIO2_1"), constant("PIO2_2"), constant("PIO2_3")),
                pio2
            );
        }
    }
}
