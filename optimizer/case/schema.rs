//! The case-file format (TOML) as written by users and tools. Field names are a contract:
//! units in the names, `deny_unknown_fields` everywhere. Each section is declared once, by
//! [`section!`]: the serde struct and the table of its fields with their types
//! ([`Kind`]), which the shape check reads to report every wrong field of a file at once.
//! The device kinds of `[[devices]]` are declared the same way ([`DeviceFields`]).
//! [`super::validate`] turns a [`CaseFile`] into a checked case.

use serde::Deserialize;

/// The type a field must have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A number (an integer is read as one).
    Number,
    /// A whole number.
    Integer,
    /// A string.
    Text,
    /// true or false.
    Bool,
    /// A number or [lo, hi].
    Var,
    /// A list of whole numbers.
    IntList,
    /// A list of numbers.
    NumberList,
    /// A list of numbers, or { from, to, count }.
    Factors,
}

/// The Rust type of a field of [`Kind`] `$kind`.
macro_rules! field_type {
    (Number) => { f64 };
    (Integer) => { i64 };
    (Text) => { String };
    (Bool) => { bool };
    (Var) => { VarValue };
    (IntList) => { Vec<i64> };
    (NumberList) => { Vec<f64> };
    (Factors) => { Factors };
}

/// A section (or a device kind's fields) declared once: the serde struct, every field
/// optional, and `FIELDS`, each field's name with its [`Kind`].
macro_rules! section {
    ($(#[$meta:meta])* $name:ident { $($(#[$field_meta:meta])* $field:ident: $kind:ident,)* }) => {
        $(#[$meta])*
        #[derive(Clone, Debug, Default, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($(#[$field_meta])* pub $field: Option<field_type!($kind)>,)*
        }

        impl $name {
            /// Every field with the type it must have.
            pub const FIELDS: &'static [(&'static str, Kind)] =
                &[$((stringify!($field), Kind::$kind),)*];
        }
    };
}

/// A whole case file, declared once: the struct and `TOP` (its text fields) and `SECTIONS`
/// (each section's name and fields).
macro_rules! case_file {
    (
        $(#[$meta:meta])* $name:ident {
            $($(#[$top_meta:meta])* $top:ident,)*
            ;
            $($(#[$section_meta:meta])* $section:ident: $ty:ident,)*
            ;
            $(#[$devices_meta:meta])* devices
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, Default, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($(#[$top_meta])* pub $top: Option<String>,)*
            $($(#[$section_meta])* pub $section: Option<$ty>,)*
            $(#[$devices_meta])*
            pub devices: Option<Vec<toml::Value>>,
        }

        impl $name {
            /// The top-level text fields.
            pub const TOP: &'static [&'static str] = &[$(stringify!($top),)*];
            /// Every section with its fields.
            pub const SECTIONS: &'static [(&'static str, &'static [(&'static str, Kind)])] =
                &[$((stringify!($section), $ty::FIELDS),)*];
        }
    };
}

case_file! {
    /// A whole case file.
    CaseFile {
        /// A short name for reports (default: the file name).
        name,
        /// Free text.
        description,
        ;
        /// The cable.
        cable: CableSection,
        /// Air.
        environment: EnvironmentSection,
        /// The device kind of a one-device case (shorthand for a one-entry `[[devices]]`).
        device: DeviceSection,
        /// The one-device case's parameters: fixed values or `[lo, hi]` bounds.
        design: DesignSection,
        /// What to optimise.
        objective: ObjectiveSection,
        /// Tension scenarios.
        robust: RobustSection,
        /// The damping criterion.
        requirement: RequirementSection,
        /// Sweep stage settings.
        sweep: SweepSection,
        /// Refinement settings.
        solver: SolverSection,
        /// Hardware sizing inputs for the specification.
        spec: SpecSection,
        /// The MR element's force law (amplitude-dependent damping, `simulate`).
        mr: MrSection,
        ;
        /// `[[devices]]`: each entry a table whose `kind` picks its fields
        /// ([`DeviceFields`]), read entry by entry so that a problem names its index.
        devices
    }
}

section! {
    /// `[cable]`: physical data, or `lambda2` (and optionally `omega0_rad_s`) alone.
    CableSection {
        /// Chord length L, m.
        length_m: Number,
        /// Mass per unit length, kg/m.
        mass_per_m: Number,
        /// Chord tension T, N.
        tension_n: Number,
        /// Horizontal tension H, N (instead of `tension_n`).
        horizontal_tension_n: Number,
        /// Axial stiffness EA, N.
        axial_stiffness_n: Number,
        /// Young's modulus E, Pa (with `area_m2`).
        youngs_modulus_pa: Number,
        /// Steel area A, m².
        area_m2: Number,
        /// Chord inclination, degrees.
        inclination_deg: Number,
        /// Outer diameter D, m.
        diameter_m: Number,
        /// Irvine's λ² of a nondimensional cable.
        lambda2: Number,
        /// ω0 of a nondimensional cable, rad/s (for frequencies in Hz).
        omega0_rad_s: Number,
        /// Flexural rigidity EI, N·m²: the cable is a tensioned beam (physical cables; with `ends`).
        flexural_rigidity_n_m2: Number,
        /// The bending parameter ξ = L√(T/EI) instead of `flexural_rigidity_n_m2` (with `ends`).
        bending_xi: Number,
        /// The beam's ends, "clamped" or "hinged" (required with bending).
        ends: Text,
        /// Intrinsic (mass-proportional) cable damping, as the bare cable's mode-1 ζ at the
        /// nominal tension (default 0).
        intrinsic_damping_ratio: Number,
    }
}

section! {
    /// `[environment]`.
    EnvironmentSection {
        /// Air density, kg/m³ (default [`DEFAULT_AIR_DENSITY`](super::rules::DEFAULT_AIR_DENSITY)).
        air_density: Number,
    }
}

section! {
    /// `[device]`.
    DeviceSection {
        /// `"tmd"` or `"viscous"`.
        kind: Text,
    }
}

/// A design variable: a fixed number or `[lo, hi]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum VarValue {
    /// Fixed.
    Fixed(f64),
    /// Free between bounds.
    Range(Vec<f64>),
}

section! {
    /// `[design]`: each variable in nondimensional or physical form, not both.
    DesignSection {
        /// r1 = x/L.
        position: Var,
        /// Distance from the lower anchorage, m.
        position_m: Var,
        /// μ = M/(mL).
        mass_ratio: Var,
        /// TMD mass M, kg.
        mass_kg: Var,
        /// ν = ω_d/ω0.
        freq_ratio: Var,
        /// TMD spring rate K, N/m.
        stiffness_n_per_m: Var,
        /// η = C/(2Mω_d).
        damping_ratio: Var,
        /// ξ_v = C_v/(2mLω0).
        viscous_coef: Var,
        /// Dashpot coefficient C (TMD) or C_v (viscous), N·s/m.
        damping_n_s_per_m: Var,
    }
}

section! {
    /// `[objective]`.
    ObjectiveSection {
        /// `"max-min-damping"`, `"weighted-damping"` or `"min-mass"`.
        kind: Text,
        /// Mode numbers (0 = the damper mode).
        modes: IntList,
        /// Weights, one per listed mode.
        weights: NumberList,
    }
}

/// Tension factors: a list, or `{ from, to, count }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Factors {
    /// Explicit list.
    List(Vec<f64>),
    /// Evenly spaced.
    Range {
        /// First factor.
        from: f64,
        /// Last factor.
        to: f64,
        /// How many.
        count: i64,
    },
}

section! {
    /// `[robust]`.
    RobustSection {
        /// Cable tension factors of the scenarios.
        tension_factors: Factors,
        /// Re-choose the MR damping ratio per scenario (TMD only).
        adaptive_damping: Bool,
    }
}

section! {
    /// `[requirement]`.
    RequirementSection {
        /// Scruton number Sc = mζ/(ρ_air D²) every listed mode must reach (default [`DEFAULT_SCRUTON`](super::rules::DEFAULT_SCRUTON)).
        scruton: Number,
        /// Or the damping ratio directly (nondimensional cables).
        damping_ratio: Number,
        /// Largest damper stroke amplitude at the design amplitude, m.
        max_stroke_m: Number,
        /// Largest damper (MR element) force amplitude at the design amplitude, N.
        max_force_n: Number,
    }
}

section! {
    /// `[sweep]`.
    SweepSection {
        /// Cable modes computed per design (default [`DEFAULT_MODES`](super::rules::DEFAULT_MODES), at least the highest listed).
        modes: Integer,
        /// Grid values per free variable (default: about [`TARGET_EVALUATIONS`](crate::refine::pipeline::TARGET_EVALUATIONS)
        /// evaluations in all).
        resolution: Integer,
        /// Candidates handed to the refinement (default [`DEFAULT_CANDIDATES`](super::rules::DEFAULT_CANDIDATES)).
        candidates: Integer,
        /// `"auto"`, `"gpu"` or `"cpu"` (the command line overrides).
        backend: Text,
    }
}

section! {
    /// `[solver]`.
    SolverSection {
        /// Trust-region iterations per candidate (default [`DEFAULT_MAX_ITERATIONS`](super::rules::DEFAULT_MAX_ITERATIONS)).
        max_iterations: Integer,
        /// Stop when the predicted improvement falls below this (default [`DEFAULT_TOLERANCE`](super::rules::DEFAULT_TOLERANCE)).
        tolerance: Number,
        /// Initial trust radius, as a fraction of each variable's range (default [`DEFAULT_TRUST_RADIUS`](super::rules::DEFAULT_TRUST_RADIUS)).
        trust_radius: Number,
    }
}

section! {
    /// `[spec]`: inputs of the fabrication specification.
    SpecSection {
        /// Design cable amplitude at the antinode of the first target mode, m (default: D).
        design_amplitude_m: Number,
        /// Passive viscous part C0 of the MR element, N·s/m (default [`DEFAULT_MR_PASSIVE_N_S_PER_M`](super::rules::DEFAULT_MR_PASSIVE_N_S_PER_M)).
        mr_passive_n_s_per_m: Number,
        /// The cable's own damping c̄ = c/(mω0) for the forced-response plot (default [`DEFAULT_CABLE_DAMPING`](super::rules::DEFAULT_CABLE_DAMPING)).
        cable_damping: Number,
    }
}

section! {
    /// `[mr]`: the MR element that takes the place of the design's dashpot (docs/model.md §11).
    MrSection {
        /// `"viscous"`, `"bingham"` or `"bouc-wen"`.
        model: Text,
        /// Viscous: C, N·s/m (default: the design's coefficient).
        coef_n_s_per_m: Number,
        /// Bingham (and explicit Bouc–Wen): C0 at 0 A (or at every current), N·s/m.
        c0_n_s_per_m: Number,
        /// Bingham (and explicit Bouc–Wen): C0's rise per ampere, N·s/(m·A).
        c0_n_s_per_m_per_a: Number,
        /// Bingham: F_y at 0 A (or at every current), N.
        yield_force_n: Number,
        /// Bingham: F_y's rise per ampere, N/A.
        yield_force_n_per_a: Number,
        /// Bingham and explicit Bouc–Wen: a table's currents, A, increasing (with the model's
        /// `table_*` lists, of the same length).
        table_current_a: NumberList,
        /// Bingham and explicit Bouc–Wen: C0 per table current, N·s/m.
        table_c0_n_s_per_m: NumberList,
        /// Bingham: F_y per table current, N.
        table_yield_force_n: NumberList,
        /// Bouc–Wen: the parameter set (`"spencer-1997"`, the default), or `"explicit"`:
        /// the fields below, in the current (what `identify mr` writes).
        parameters: Text,
        /// Bouc–Wen, explicit: α at 0 A (or at every current), N/m.
        alpha_n_per_m: Number,
        /// Bouc–Wen, explicit: α's rise per ampere, N/(m·A).
        alpha_n_per_m_per_a: Number,
        /// Bouc–Wen, explicit: c1 at 0 A (or at every current), N·s/m.
        c1_n_s_per_m: Number,
        /// Bouc–Wen, explicit: c1's rise per ampere, N·s/(m·A).
        c1_n_s_per_m_per_a: Number,
        /// Bouc–Wen, explicit: α per table current, N/m.
        table_alpha_n_per_m: NumberList,
        /// Bouc–Wen, explicit: c1 per table current, N·s/m.
        table_c1_n_s_per_m: NumberList,
        /// Bouc–Wen, explicit: k0, N/m.
        k0_n_per_m: Number,
        /// Bouc–Wen, explicit: k1, N/m (the accumulator).
        k1_n_per_m: Number,
        /// Bouc–Wen, explicit: γ, m⁻ⁿ.
        gamma_per_m_n: Number,
        /// Bouc–Wen, explicit: β, m⁻ⁿ.
        beta_per_m_n: Number,
        /// Bouc–Wen, explicit: A (nondimensional).
        a: Number,
        /// Bouc–Wen, explicit: the exponent n.
        n: Number,
        /// Bouc–Wen, explicit: the coil filter's rate η, 1/s (default 190, Spencer's).
        filter_rate_per_s: Number,
        /// Bouc–Wen, explicit affine law: the current it holds to, A (default 100).
        max_current_a: Number,
        /// Bouc–Wen: forces and coefficients scaled by this (default 1).
        force_scale: Number,
        /// Bouc–Wen: command volts per ampere (default 1).
        volts_per_a: Number,
        /// The coil current, A, or a list of current levels.
        current_a: Var,
        /// The peak stroke velocity of the test records the law was fitted to, m/s (with
        /// `fitted_max_stroke_m`; `identify mr` writes both): the amplitude study warns where
        /// it uses the law beyond.
        fitted_max_velocity_m_s: Number,
        /// The largest stroke amplitude of those records, m.
        fitted_max_stroke_m: Number,
    }
}

/// The fields every device kind has: where it sits.
macro_rules! device_section {
    ($(#[$meta:meta])* $name:ident { $($rest:tt)* }) => {
        section! {
            $(#[$meta])*
            $name {
                /// r = x/L.
                position: Var,
                /// Distance from the lower anchorage, m.
                position_m: Var,
                $($rest)*
            }
        }
    };
}

device_section! {
    /// `kind = "tmd"`: a tuned mass on a spring and a dashpot.
    TmdFields {
        /// μ = M/(mL).
        mass_ratio: Var,
        /// The mass M, kg.
        mass_kg: Var,
        /// ν = ω_d/ω0.
        freq_ratio: Var,
        /// The spring rate K, N/m.
        stiffness_n_per_m: Var,
        /// η = C/(2Mω_d).
        damping_ratio: Var,
        /// The dashpot C, N·s/m.
        damping_n_s_per_m: Var,
    }
}

device_section! {
    /// `kind = "inerter"`: a grounded tuned inerter damper.
    InerterFields {
        /// b/(mL).
        inertance_ratio: Var,
        /// The inertance b, kg.
        inertance_kg: Var,
        /// ν = √(k/b)/ω0.
        freq_ratio: Var,
        /// The spring rate k, N/m.
        stiffness_n_per_m: Var,
        /// η = c/(2bω).
        damping_ratio: Var,
        /// The dashpot c, N·s/m.
        damping_n_s_per_m: Var,
    }
}

device_section! {
    /// `kind = "viscous"`: a dashpot to the deck, with an optional support and parallel
    /// spring.
    ViscousFields {
        /// ξ_v = C_v/(2mLω0).
        viscous_coef: Var,
        /// The dashpot C_v, N·s/m.
        damping_n_s_per_m: Var,
        /// The support's stiffness k_s·L/T.
        support_stiffness: Var,
        /// The support's stiffness, N/m.
        support_stiffness_n_per_m: Var,
        /// A spring beside the dashpot, k·L/T (negative: a negative-stiffness damper).
        parallel_stiffness: Var,
        /// The spring beside the dashpot, N/m.
        parallel_stiffness_n_per_m: Var,
    }
}

device_section! {
    /// `kind = "spring"`: a spring to the deck.
    SpringFields {
        /// k·L/T.
        stiffness: Var,
        /// k, N/m.
        stiffness_n_per_m: Var,
    }
}

device_section! {
    /// `kind = "network"`: any network of the nondimensional elements.
    NetworkFields {
        /// E.g. `"series(parallel(spring(40), dashpot(0.5)), inerter(0.01))"`.
        network: Text,
    }
}

/// The device kinds' fields, declared once: the enum of their typed fields (tagged by `kind`)
/// and `KINDS` (each kind's name and fields), by [`crate::model::DeviceKind`]'s names.
macro_rules! device_kinds {
    ($($(#[$meta:meta])* $variant:ident = $key:literal ($fields:ident),)*) => {
        /// One `[[devices]]` entry, by its `kind`.
        #[derive(Clone, Debug, Deserialize)]
        #[serde(tag = "kind")]
        pub enum DeviceFields {
            $($(#[$meta])* #[serde(rename = $key)] $variant($fields),)*
        }

        impl DeviceFields {
            /// Every kind's name with its fields (besides `kind`).
            pub const KINDS: &'static [(&'static str, &'static [(&'static str, Kind)])] =
                &[$(($key, $fields::FIELDS),)*];

            /// The entry's kind.
            pub fn kind(&self) -> crate::model::DeviceKind {
                match self {
                    $(DeviceFields::$variant(_) => crate::model::DeviceKind::$variant,)*
                }
            }
        }
    };
}

device_kinds! {
    /// A tuned mass damper.
    Tmd = "tmd" (TmdFields),
    /// A viscous damper.
    Viscous = "viscous" (ViscousFields),
    /// A tuned inerter damper.
    Inerter = "inerter" (InerterFields),
    /// A spring.
    Spring = "spring" (SpringFields),
    /// A free-form network.
    Network = "network" (NetworkFields),
}
