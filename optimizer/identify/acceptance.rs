//! The acceptance check of an installed damper (docs/model.md §13): each target mode of the
//! design matched by frequency to a measured mode, its measured ζ against the required ζ
//! (Sc ≥ 10, §7) beside the design's prediction.

/// A measured mode as the check reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredMode {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// ζ.
    pub zeta: f64,
    /// Its standard error (or scatter).
    pub zeta_std: f64,
    /// Its shape over the channels (SSI), empty for one channel.
    pub shape: Vec<f64>,
}

impl From<&super::decay::IdentifiedMode> for MeasuredMode {
    fn from(m: &super::decay::IdentifiedMode) -> Self {
        MeasuredMode {
            frequency_hz: m.frequency_hz,
            zeta: m.zeta,
            zeta_std: m.zeta_std,
            shape: Vec::new(),
        }
    }
}

impl From<&super::ssi::SsiMode> for MeasuredMode {
    fn from(m: &super::ssi::SsiMode) -> Self {
        MeasuredMode {
            frequency_hz: m.frequency_hz,
            zeta: m.zeta,
            zeta_std: m.zeta_std,
            shape: m.shape.clone(),
        }
    }
}

/// A mode of the design as its result predicts it (nominal tension).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PredictedMode {
    /// Cable mode number.
    pub number: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// ζ.
    pub zeta: f64,
}

/// One target mode's verdict.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AcceptanceRow {
    /// Cable mode number.
    pub mode: usize,
    /// The design's frequency, Hz.
    pub predicted_hz: f64,
    /// The design's ζ.
    pub predicted_zeta: f64,
    /// The matched measured frequency, Hz (`None`: no measured mode near it).
    pub measured_hz: Option<f64>,
    /// The measured ζ.
    pub measured_zeta: Option<f64>,
    /// Its standard error.
    pub measured_zeta_std: Option<f64>,
    /// The required ζ, if the design has a requirement.
    pub required_zeta: Option<f64>,
    /// `meets`, `misses` or `not measured`.
    pub verdict: &'static str,
    /// MAC of the measured shape with the taut string's mode, sin(nπx/L), at the channels'
    /// positions: a check that the frequency matched the right mode (SSI on two or more
    /// channels whose names carry their positions, `a_2.01m`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub taut_shape_mac: Option<f64>,
}

/// Where the channels are: their positions along the chord and the chord's length, m.
#[derive(Clone, Copy, Debug)]
pub struct ChannelPlaces<'a> {
    /// One per shape entry.
    pub positions_m: &'a [f64],
    /// L.
    pub length_m: f64,
}

/// MAC of `shape` with sin(nπx/L) at the channels.
fn taut_mac(shape: &[f64], n: usize, at: &ChannelPlaces) -> Option<f64> {
    if shape.len() < 2 || shape.len() != at.positions_m.len() {
        return None;
    }
    let model: Vec<f64> = at
        .positions_m
        .iter()
        .map(|x| (n as f64 * std::f64::consts::PI * x / at.length_m).sin())
        .collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let (pm, pp, mm) = (dot(shape, &model), dot(shape, shape), dot(&model, &model));
    (pp > 0.0 && mm > 0.0).then(|| pm * pm / (pp * mm))
}

/// A measured mode matches a predicted one within this relative frequency difference.
pub const MATCH_TOL: f64 = 0.15;

/// The verdict on each of `targets` (cable mode numbers) of `design`: the nearest measured
/// mode within [`MATCH_TOL`] in frequency (each measured mode used once, nearest pairs first).
/// A mode meets the requirement when its measured ζ reaches `required` (without one, when
/// it is measured).
pub fn check(
    measured: &[MeasuredMode],
    design: &[PredictedMode],
    targets: &[usize],
    required: Option<f64>,
    places: Option<ChannelPlaces>,
) -> Vec<AcceptanceRow> {
    let predicted: Vec<&PredictedMode> = targets
        .iter()
        .filter_map(|n| design.iter().find(|m| m.number == *n))
        .collect();
    // Pairs (target, measured) by relative distance, nearest first.
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, p) in predicted.iter().enumerate() {
        for (j, m) in measured.iter().enumerate() {
            let d = (m.frequency_hz / p.frequency_hz - 1.0).abs();
            if d <= MATCH_TOL {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut matched: Vec<Option<usize>> = vec![None; predicted.len()];
    let mut taken = vec![false; measured.len()];
    for (_, i, j) in pairs {
        if matched[i].is_none() && !taken[j] {
            matched[i] = Some(j);
            taken[j] = true;
        }
    }
    predicted
        .iter()
        .zip(matched)
        .map(|(p, j)| {
            let m = j.map(|j| &measured[j]);
            let verdict = match (m, required) {
                (None, _) => "not measured",
                (Some(m), Some(z)) if m.zeta < z => "misses",
                _ => "meets",
            };
            AcceptanceRow {
                mode: p.number,
                predicted_hz: p.frequency_hz,
                predicted_zeta: p.zeta,
                measured_hz: m.map(|m| m.frequency_hz),
                measured_zeta: m.map(|m| m.zeta),
                measured_zeta_std: m.map(|m| m.zeta_std),
                required_zeta: required,
                verdict,
                taut_shape_mac: m
                    .zip(places.as_ref())
                    .and_then(|(m, at)| taut_mac(&m.shape, p.number, at)),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(f: f64, zeta: f64) -> MeasuredMode {
        MeasuredMode {
            frequency_hz: f,
            zeta,
            zeta_std: 0.0001,
            shape: Vec::new(),
        }
    }

    #[test]
    fn target_modes_are_matched_by_frequency_and_judged_against_the_requirement() {
        let design = [
            PredictedMode {
                number: 1,
                frequency_hz: 1.13,
                zeta: 0.012,
            },
            PredictedMode {
                number: 2,
                frequency_hz: 2.26,
                zeta: 0.011,
            },
            PredictedMode {
                number: 3,
                frequency_hz: 3.39,
                zeta: 0.010,
            },
        ];
        // Mode 1 measured a little low and well damped, mode 2 under the requirement, mode 3
        // not in the record (a peak at 4.5 Hz is too far from it).
        let rows = check(
            &[
                measured(2.2, 0.004),
                measured(1.10, 0.011),
                measured(4.5, 0.02),
            ],
            &design,
            &[1, 2, 3],
            Some(0.0062),
            None,
        );
        let verdicts: Vec<&str> = rows.iter().map(|r| r.verdict).collect();
        assert_eq!(verdicts, vec!["meets", "misses", "not measured"]);
        assert_eq!(rows[0].measured_hz, Some(1.10));
        assert_eq!(rows[1].measured_zeta, Some(0.004));
        // Without a requirement, a measured mode meets it.
        let rows = check(&[measured(1.13, 0.001)], &design, &[1], None, None);
        assert_eq!(rows[0].verdict, "meets");
        assert_eq!(rows[0].taut_shape_mac, None);
        // With the channels' places, the shape checks the match: mode 1's shape at 0.2, 0.5,
        // 0.8 L is mode 1's (MAC 1), not mode 2's.
        let places = ChannelPlaces {
            positions_m: &[20.0, 50.0, 80.0],
            length_m: 100.0,
        };
        let sin = |n: f64| -> Vec<f64> {
            places
                .positions_m
                .iter()
                .map(|x| (n * std::f64::consts::PI * x / 100.0).sin())
                .collect()
        };
        let with_shape = |f: f64, n: f64| MeasuredMode {
            shape: sin(n),
            ..measured(f, 0.01)
        };
        let rows = check(
            &[with_shape(1.13, 1.0), with_shape(2.26, 1.0)],
            &design,
            &[1, 2],
            None,
            Some(places),
        );
        assert!((rows[0].taut_shape_mac.unwrap() - 1.0).abs() < 1e-12);
        // sin(2πx/L) at 0.2, 0.5, 0.8 L is (0.951, 0, −0.951), orthogonal to mode 1's.
        assert!(rows[1].taut_shape_mac.unwrap() < 1e-12);
    }
}
