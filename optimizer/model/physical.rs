//! Physical cable data and their nondimensional parameters (docs/model.md §1, §4, §7).

use super::bare::bare_modes;
use super::characteristic::CableModel;

/// Standard gravity, m/s².
pub const GRAVITY_M_S2: f64 = 9.80665;

/// A stay cable in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableProperties {
    /// Chord length L, m.
    pub length_m: f64,
    /// Mass per unit length m, kg/m.
    pub mass_per_m: f64,
    /// Chord tension T, N.
    pub tension_n: f64,
    /// Axial stiffness EA, N; `f64::INFINITY` for an inextensible cable.
    pub axial_stiffness_n: f64,
    /// Inclination θ of the chord to the horizontal, degrees.
    pub inclination_deg: f64,
    /// Outer diameter D, m (for the Scruton number).
    pub diameter_m: f64,
}

impl CableProperties {
    /// ω0 = (π/L)√(T/m), rad/s: the taut-string fundamental.
    pub fn omega0_rad_s(&self) -> f64 {
        std::f64::consts::PI / self.length_m * (self.tension_n / self.mass_per_m).sqrt()
    }

    /// mg·L·cosθ/T = 8d/L, the sag-to-span measure.
    fn sag_ratio(&self) -> f64 {
        self.mass_per_m * GRAVITY_M_S2 * self.length_m * self.inclination_deg.to_radians().cos()
            / self.tension_n
    }

    /// Mid-span sag d, perpendicular to the chord, m.
    pub fn sag_m(&self) -> f64 {
        self.sag_ratio() * self.length_m / 8.0
    }

    /// Effective cable length L_e = L(1 + (8d/L)²/8), m.
    pub fn effective_length_m(&self) -> f64 {
        self.length_m * (1.0 + self.sag_ratio().powi(2) / 8.0)
    }

    /// Irvine's λ² = (mgL cosθ/T)²·(L/L_e)·EA/T.
    pub fn lambda2(&self) -> f64 {
        self.sag_ratio().powi(2)
            * (self.length_m / self.effective_length_m())
            * self.axial_stiffness_n
            / self.tension_n
    }

    /// The cable model these data give (taut when λ² is exactly zero).
    pub fn model(&self) -> CableModel<f64> {
        CableModel::from_lambda2(self.lambda2())
    }

    /// Bare-cable frequencies of the first `count` modes, Hz.
    pub fn bare_frequencies_hz(&self, count: usize) -> Vec<f64> {
        let omega0 = self.omega0_rad_s();
        bare_modes(&self.model(), count)
            .into_iter()
            .map(|m| m.freq * omega0 / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// m/(ρ_air D²), the mass parameter of the Scruton number.
    pub fn mass_parameter(&self, air_density: f64) -> f64 {
        self.mass_per_m / (air_density * self.diameter_m * self.diameter_m)
    }

    /// The modal damping ratio a Scruton number Sc = mζ/(ρ_air D²) requires (docs/model.md §7).
    pub fn required_damping_ratio(&self, scruton: f64, air_density: f64) -> f64 {
        scruton / self.mass_parameter(air_density)
    }

    /// Scruton number of a mode with damping ratio ζ.
    pub fn scruton(&self, zeta: f64, air_density: f64) -> f64 {
        zeta * self.mass_parameter(air_density)
    }

    /// Total cable mass m·L, kg.
    pub fn cable_mass_kg(&self) -> f64 {
        self.mass_per_m * self.length_m
    }

    /// The same cable at another chord tension (temperature or load scenarios).
    pub fn with_tension(&self, tension_n: f64) -> Self {
        Self { tension_n, ..*self }
    }
}

/// A TMD in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicalTmd {
    /// Mass M, kg.
    pub mass_kg: f64,
    /// Spring rate K, N/m.
    pub stiffness_n_per_m: f64,
    /// Dashpot coefficient C, N·s/m.
    pub damping_n_s_per_m: f64,
}

impl PhysicalTmd {
    /// M = μmL, K = M(νω0)², C = 2ηMνω0 (docs/model.md §1).
    pub fn from_ratios(
        cable: &CableProperties,
        mass_ratio: f64,
        freq_ratio: f64,
        damping_ratio: f64,
    ) -> Self {
        let mass_kg = mass_ratio * cable.cable_mass_kg();
        let omega_d = freq_ratio * cable.omega0_rad_s();
        Self {
            mass_kg,
            stiffness_n_per_m: mass_kg * omega_d * omega_d,
            damping_n_s_per_m: 2.0 * damping_ratio * mass_kg * omega_d,
        }
    }

    /// (μ, ν, η) of this TMD on a cable.
    pub fn ratios(&self, cable: &CableProperties) -> (f64, f64, f64) {
        let mass_ratio = self.mass_kg / cable.cable_mass_kg();
        let omega_d = self.natural_frequency_rad_s();
        let freq_ratio = omega_d / cable.omega0_rad_s();
        let damping_ratio = self.damping_n_s_per_m / (2.0 * self.mass_kg * omega_d);
        (mass_ratio, freq_ratio, damping_ratio)
    }

    /// ω_d = √(K/M), rad/s.
    pub fn natural_frequency_rad_s(&self) -> f64 {
        (self.stiffness_n_per_m / self.mass_kg).sqrt()
    }
}

/// A grounded viscous coefficient C_v (N·s/m) from ξ_v: C_v = 2ξ_v·mLω0.
pub fn viscous_coefficient_n_s_per_m(cable: &CableProperties, coef: f64) -> f64 {
    2.0 * coef * cable.cable_mass_kg() * cable.omega0_rad_s()
}

/// ξ_v from a grounded viscous coefficient C_v (N·s/m).
pub fn viscous_coef_from_physical(cable: &CableProperties, damping_n_s_per_m: f64) -> f64 {
    damping_n_s_per_m / (2.0 * cable.cable_mass_kg() * cable.omega0_rad_s())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 5-6 of the dissertation (EA from the minimal case).
    pub fn example_cable() -> CableProperties {
        CableProperties {
            length_m: 93.0,
            mass_per_m: 114.09,
            tension_n: 5.017e6,
            axial_stiffness_n: 3.2e9,
            inclination_deg: 0.0,
            diameter_m: 0.225,
        }
    }

    #[test]
    fn example_cable_matches_table_5_6() {
        let c = example_cable();
        assert!((c.omega0_rad_s() - 7.08).abs() < 0.005);
        assert!((c.mass_parameter(1.29) - 1747.0).abs() < 1.0);
        let zeta = c.required_damping_ratio(10.0, 1.29);
        assert!((zeta * 100.0 - 0.57).abs() < 0.005);
    }

    #[test]
    fn example_cable_lambda2_by_hand() {
        // (mgL/T)² EA/T with L_e ≈ L: 114.09·9.80665·93/5.017e6 = 0.0207399…
        let c = example_cable();
        let sag_ratio: f64 = 114.09 * 9.80665 * 93.0 / 5.017e6;
        let le_over_l = 1.0 + sag_ratio * sag_ratio / 8.0;
        let by_hand = sag_ratio * sag_ratio * 3.2e9 / 5.017e6 / le_over_l;
        assert!((c.lambda2() - by_hand).abs() < 1e-12);
        assert!((c.lambda2() - 0.2744).abs() < 5e-4, "{}", c.lambda2());
        assert!((c.sag_m() - sag_ratio * 93.0 / 8.0).abs() < 1e-12);
    }

    #[test]
    fn tmd_conversions_match_the_dissertation() {
        // docs/model.md §8: a 2 % TMD is M = 212.2 kg, K = 10 648.2 N/m at ν = 1, C = 420.7 N·s/m at η = 0.14.
        let c = example_cable();
        let tmd = PhysicalTmd::from_ratios(&c, 0.02, 1.0, 0.14);
        assert!((tmd.mass_kg - 212.2).abs() < 0.05);
        assert!(
            (tmd.stiffness_n_per_m - 10648.2).abs() < 1.0,
            "{}",
            tmd.stiffness_n_per_m
        );
        // The dissertation's 420.7 used the rounded ω0 = 7.08 rad/s; exact ω0 gives 420.9.
        assert!(
            (tmd.damping_n_s_per_m - 420.7).abs() < 0.25,
            "{}",
            tmd.damping_n_s_per_m
        );
        let (mu, nu, eta) = tmd.ratios(&c);
        assert!(
            (mu - 0.02).abs() < 1e-14 && (nu - 1.0).abs() < 1e-14 && (eta - 0.14).abs() < 1e-14
        );
    }

    #[test]
    fn inclination_reduces_lambda2_by_cos_squared() {
        let flat = example_cable();
        let tilted = CableProperties {
            inclination_deg: 60.0,
            ..flat
        };
        let ratio = tilted.lambda2() / flat.lambda2();
        assert!((ratio - 0.25).abs() < 1e-4);
    }
}
