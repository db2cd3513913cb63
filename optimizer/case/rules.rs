//! The one validation layer: the rules every input value obeys, whether it comes from a
//! command-line flag or a case file, with the messages that name the value. The ranges are
//! those of [`crate::model::limits`]; the defaults of optional inputs are named constants
//! here, and the documentation refers to them.

use crate::model::limits::{self, Range};
pub use crate::model::limits::{MAX_CANDIDATES, MAX_ITERATIONS};

/// Default air density ρ_air, kg/m³.
pub const DEFAULT_AIR_DENSITY: f64 = 1.225;
/// Default required Scruton number (PTI DC45.1).
pub const DEFAULT_SCRUTON: f64 = 10.0;
/// Default number of cable modes computed per design.
pub const DEFAULT_MODES: usize = 5;
/// Default number of candidates the refinement starts from.
pub const DEFAULT_CANDIDATES: usize = 6;
/// Grid values per free variable a case may ask for.
pub const RESOLUTION: (usize, usize) = (2, 1001);
/// Default trust-region iterations per candidate.
pub const DEFAULT_MAX_ITERATIONS: usize = 60;
/// Default predicted-improvement tolerance of the refinement.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;
/// Default initial trust radius, as a fraction of each variable's range.
pub const DEFAULT_TRUST_RADIUS: f64 = 0.1;
/// Default passive part C0 of the MR element, N·s/m (the dissertation's experiments).
pub const DEFAULT_MR_PASSIVE_N_S_PER_M: f64 = 100.0;
/// Default cable damping c̄ = c/(mω0) of the forced-response plot (ζ = 0.5 % in mode 1).
pub const DEFAULT_CABLE_DAMPING: f64 = 0.01;

/// A case's text (name, description) as it may reach a terminal or a report: control
/// characters (an escape sequence, a carriage return) written as `\u{1b}` escapes, the rest as
/// given.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// A number as messages print it: plain where that is short, in scientific notation for the
/// very large and the very small (never 309 digits).
pub fn show(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && value != 0.0 && !(1e-4..1e7).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// A computed number as messages print it: four significant digits, in scientific notation
/// where [`show`] would use it.
pub fn approx(value: f64) -> String {
    if !value.is_finite() || value == 0.0 {
        return format!("{value}");
    }
    let rounded: f64 = format!("{value:.3e}").parse().unwrap_or(value);
    show(rounded)
}

/// How a range reads in a message: "in [a, b]", "in (a, b]".
pub fn describe(range: &Range) -> String {
    let unit = if range.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", range.unit)
    };
    format!(
        "{}{}, {}]{unit}",
        if range.min_excluded { "(" } else { "[" },
        show(range.min),
        show(range.max)
    )
}

/// The value if it lies in `range`, else a message naming it and the range.
pub fn in_range(value: f64, range: &Range) -> Result<f64, String> {
    if !value.is_finite() {
        return Err(format!("{} is not a finite number", show(value)));
    }
    if range.contains(value) {
        Ok(value)
    } else {
        Err(format!("{} is outside {}", show(value), describe(range)))
    }
}

/// A device position r1 = x/L.
pub fn position(value: f64) -> Result<f64, String> {
    in_range(value, &limits::POSITION)
        .map_err(|e| format!("{e}: the position is x/L, strictly between the anchorages"))
}

/// Irvine's λ²: a finite value in range, or `inf` (the inextensible cable) when allowed.
pub fn lambda2(value: f64, infinite_allowed: bool) -> Result<f64, String> {
    if value == f64::INFINITY && infinite_allowed {
        return Ok(value);
    }
    in_range(value, &limits::LAMBDA2)
}

/// The bending parameter ξ = L√(T/EI).
pub fn bending_xi(value: f64) -> Result<f64, String> {
    in_range(value, &limits::BENDING_XI).map_err(|e| {
        format!("ξ = L√(T/EI) = {e} (below 5 the stay is a beam, above 10⁵ bending is negligible: leave it out)")
    })
}

/// ξ of a cable of length `length_m` and tension `tension_n` with flexural rigidity `ei`.
pub fn xi_from_rigidity(length_m: f64, tension_n: f64, ei: f64) -> Result<f64, String> {
    let ei = in_range(ei, &limits::FLEXURAL_RIGIDITY_N_M2)?;
    let xi = length_m * (tension_n / ei).sqrt();
    bending_xi(xi).map_err(|e| format!("EI = {} N·m² gives {e}", show(ei)))
}

/// Whether a cable with Irvine's λ² may be given bending: the beam is modelled taut, so a
/// nondimensional cable needs λ² = 0, and a physical one (whose λ² follows from its data) at
/// most [`limits::MAX_LAMBDA2_WITH_BENDING`], which is then neglected.
pub fn lambda2_with_bending(lambda2: f64, physical: bool) -> Result<(), String> {
    if lambda2 == 0.0 {
        return Ok(());
    }
    if !physical {
        return Err(format!(
            "bending is modelled on the taut cable: λ² must be 0 with it, not {} (sag and bending together are not modelled)",
            show(lambda2)
        ));
    }
    if lambda2 > limits::MAX_LAMBDA2_WITH_BENDING {
        return Err(format!(
            "bending is modelled on the taut cable, and this cable's λ² = {} is too large to neglect (above {}): leave the bending out, or model the sag without it",
            show(lambda2),
            show(limits::MAX_LAMBDA2_WITH_BENDING)
        ));
    }
    Ok(())
}

/// A count in `min..=max`.
pub fn count(value: u64, min: u64, max: u64, what: &str) -> Result<u64, String> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(format!("{value} is outside {min}..={max} ({what})"))
    }
}

/// The sag check of a physical cable: Irvine's flat-profile theory holds up to
/// d/L = [`limits::MAX_SAG_RATIO`].
pub fn sag_ratio(sag_m: f64, length_m: f64) -> Result<(), String> {
    let ratio = sag_m / length_m;
    if ratio.is_finite() && ratio <= limits::MAX_SAG_RATIO {
        Ok(())
    } else {
        Err(format!(
            "the cable sags {} m over {} m (d/L = {}): the theory holds for a taut cable, d/L ≤ {}; raise the tension or check the units",
            approx(sag_m),
            show(length_m),
            approx(ratio),
            limits::MAX_SAG_RATIO
        ))
    }
}

/// A number with `digits` significant digits, thousands not grouped; in scientific notation
/// below 10⁻⁴ and from 10¹⁵ in magnitude (a node's 2.76e-17 m stroke, not 19 decimals).
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-4..15).contains(&magnitude) {
        let decimals = digits.saturating_sub(1);
        return format!("{x:.decimals$e}");
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_short() {
        assert_eq!(show(1e308), "1e308");
        assert_eq!(show(0.5), "0.5");
        assert_eq!(show(93.0), "93");
        assert_eq!(show(-2.5e-9), "-2.5e-9");
        assert_eq!(show(f64::NEG_INFINITY), "-inf");
        assert_eq!(approx(106022.14481249999), "106000");
        assert_eq!(approx(1.0752688172043), "1.075");
        assert_eq!(approx(1.2e306), "1.2e306");
    }

    #[test]
    fn ranges_name_the_value_and_the_bounds() {
        assert_eq!(position(0.5), Ok(0.5));
        let e = position(1.5).unwrap_err();
        assert!(e.contains("1.5") && e.contains("[0.0001, 0.9999]"), "{e}");
        assert!(position(f64::NAN).unwrap_err().contains("not a finite"));
        assert!(
            in_range(1e308, &limits::MASS_RATIO)
                .unwrap_err()
                .contains("1e308")
        );
        assert!(in_range(0.0, &limits::WEIGHT).is_err());
        assert_eq!(lambda2(f64::INFINITY, true), Ok(f64::INFINITY));
        assert!(lambda2(f64::INFINITY, false).is_err());
    }
}
