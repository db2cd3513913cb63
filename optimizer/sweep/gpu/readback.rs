//! Decoding what a chunk reads back: the ordered-integer axis maxima and the field rows
//! (the staging buffers are mapped by `GpuContext::read`).

use super::super::backend::{FieldPoint, Precision};
use super::super::point::MAX_MODES;
use super::prelude::{
    F32_SIGN_BIT, FIELD_MODES, FIELD_OBJECTIVE, FIELD_STATUS, FIELD_VALID, KernelConfig,
};

/// The f32 an axis-maximum atomic holds: `ordered_bits` (sweep.wgsl) maps f32 to u32 so that
/// unsigned order is float order (a positive float gets its sign bit set, a negative one all
/// bits flipped); 0 is the cleared value, −∞.
pub(super) fn decode_ordered(bits: u32) -> f64 {
    if bits == 0 {
        return f64::NEG_INFINITY;
    }
    let raw = if bits & F32_SIGN_BIT != 0 {
        bits & !F32_SIGN_BIT
    } else {
        !bits
    };
    f32::from_bits(raw) as f64
}

/// Appends the field rows of a chunk: per point (objective, status, valid mask, (ζ, |S|) per
/// mode index) in the backend's precision.
pub(super) fn decode_field(
    raw: &[u8],
    config: KernelConfig,
    modes: usize,
    rows: &mut Vec<FieldPoint>,
) {
    let values: Vec<f64> = match config.precision {
        Precision::F32 => bytemuck::cast_slice::<u8, f32>(raw)
            .iter()
            .map(|&x| x as f64)
            .collect(),
        Precision::F64 => bytemuck::cast_slice::<u8, f64>(raw).to_vec(),
    };
    for p in values.chunks_exact(config.field_stride()) {
        let valid = p[FIELD_VALID] as u32;
        let mut point = FieldPoint {
            objective: p[FIELD_OBJECTIVE],
            status: p[FIELD_STATUS] as u32,
            zeta: [f64::NAN; MAX_MODES + 1],
            freq: [f64::NAN; MAX_MODES + 1],
        };
        for k in 0..=modes {
            if valid >> k & 1 == 1 {
                point.zeta[k] = p[FIELD_MODES + 2 * k];
                point.freq[k] = p[FIELD_MODES + 2 * k + 1];
            }
        }
        rows.push(point);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The encoding `ordered_bits` documents (sweep.wgsl), for the test's known values.
    fn ordered(x: f32) -> u32 {
        let b = x.to_bits();
        if b & 0x8000_0000 != 0 {
            !b
        } else {
            b | 0x8000_0000
        }
    }

    #[test]
    fn axis_maxima_decode_to_the_float_and_keep_its_order() {
        let values = [
            f32::NEG_INFINITY,
            -3.0e38,
            -1.0,
            -1e-30,
            -0.0,
            0.0,
            1e-30,
            0.01,
            0.5,
            3.0e38,
        ];
        for w in values.windows(2) {
            assert!(ordered(w[0]) <= ordered(w[1]), "{w:?}");
        }
        for &v in &values[1..] {
            assert_eq!(decode_ordered(ordered(v)), v as f64, "{v}");
        }
        // A cleared atomic (no point recorded) reads as −∞.
        assert_eq!(decode_ordered(0), f64::NEG_INFINITY);
    }

    #[test]
    fn field_rows_decode_the_valid_modes_only() {
        let config = KernelConfig {
            precision: Precision::F32,
            modes: 2,
            top_k: 1,
            beams: false,
        };
        // objective, status, valid = 0b101 (modes 0 and 2), then (ζ, |S|) for modes 0, 1, 2.
        let row: [f32; 9] = [0.25, 0.0, 5.0, 0.04, 0.9, 9.0, 9.0, 0.02, 2.0];
        let mut rows = Vec::new();
        decode_field(bytemuck::cast_slice(&row), config, 2, &mut rows);
        assert_eq!(rows.len(), 1);
        let r = rows[0];
        assert_eq!((r.objective, r.status), (0.25, 0));
        assert!((r.zeta[0] - 0.04).abs() < 1e-7 && (r.freq[2] - 2.0).abs() < 1e-7);
        assert!(r.zeta[1].is_nan() && r.freq[1].is_nan());
    }
}
