//! Unit tests of `model/forced` (moved beside it: over 300 lines).

use super::*;

#[test]
fn one_device_system_motions_are_the_one_device_mode_shapes() {
    use crate::model::network::Network;
    let tmd = Device::Tmd {
        mass_ratio: 0.02,
        freq_ratio: 0.97,
        damping_ratio: 0.08,
    };
    let cases = [
        (0.0, tmd, Network::tmd(0.02, 0.97, 0.08), 0.3),
        (1.5, tmd, Network::tmd(0.02, 0.97, 0.08), 0.45),
        (
            0.7,
            Device::Viscous { coef: 0.8 },
            Network::Dashpot(0.8),
            0.04,
        ),
    ];
    use crate::model::beam::Ends;
    // The beam's with one device (the pieces' field, [`BeamField::free_with`], against
    // the one-device mode shape).
    let beams = [
        (
            Some((50.0, Ends::Clamped)),
            tmd,
            Network::tmd(0.02, 0.97, 0.08),
            0.3,
        ),
        (
            Some((200.0, Ends::Hinged)),
            Device::Viscous { coef: 0.8 },
            Network::Dashpot(0.8),
            0.03,
        ),
    ];
    let cases = cases.map(|(l, d, n, r)| (l, None, d, n, r));
    let beams = beams.map(|(b, d, n, r)| (0.0, b, d, n, r));
    // With intrinsic damping too (c̄ = 0.05, exaggerated: mode 1's ζ 2.5 %).
    let all = cases.into_iter().chain(beams);
    for ((lambda2, bending, device, network, position), c_bar) in
        all.flat_map(|c| [(c.clone(), 0.0), (c, 0.05)])
    {
        let model = CableModel::with_bending(lambda2, bending).unwrap();
        let sys = Closed::new(model, device, position).with_intrinsic(c_bar);
        let mut system = System::new(lambda2, c_bar, vec![(position, network)]).unwrap();
        if let Some((xi, ends)) = bending {
            system = system.with_bending(xi, ends).unwrap();
        }
        let spectrum = crate::roots::solve_modes(&sys, 3);
        assert!(spectrum.verified);
        for n in 1..=3 {
            let s = spectrum.cable(n).unwrap().s.unwrap();
            let m = device_motions(&system, s)[0];
            let (part, stroke) = (device_participation(&sys, s), device_stroke(&sys, s));
            assert!(
                (m.participation - part).abs() < 1e-7,
                "{n}: {m:?} vs {part}"
            );
            assert!((m.stroke - stroke).abs() < 1e-7, "{n}: {m:?} vs {stroke}");
            let z = device_term(&device, s).abs();
            assert!((m.force - z * part).abs() < 1e-7 * (1.0 + z), "{n}: {m:?}");
        }
    }
}

#[test]
fn devices_at_a_node_do_not_move_and_participation_never_exceeds_one() {
    // Random systems (fixed seed) of 1–3 devices on the string and the sagging cable,
    // half of them at exact binary fractions of the span (1/2, 1/4, 3/4, 1/8, …). In every
    // cable mode the participation is at most 1. Where every device sits at a node of the
    // bare cable's mode n (n even with sag: its antisymmetric modes, which the sag term
    // does not touch), the bare root S = n·i is a root of the system and the devices
    // stand still in it. Independent checks of the shooting field: one device against
    // the one-device closed form (sag included), several on the string against the
    // hinged tensioned beam of ξ = 10⁵ (the compound-matrix pieces, a different
    // formulation), within the beam's O(1/ξ).
    use crate::model::beam::Ends;
    use crate::model::network::Network;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let fractions = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];
    let mut node_modes = 0;
    for case in 0..60 {
        let p = 1 + (uniform() * 3.0) as usize;
        let lambda2 = if case % 2 == 0 {
            0.0
        } else {
            0.5 + 4.0 * uniform()
        };
        let at_fractions = case % 4 < 2;
        let mut taken: Vec<f64> = Vec::new();
        let devices: Vec<(f64, Device<f64>)> = (0..p)
            .map(|_| {
                let r = loop {
                    let r = if at_fractions {
                        fractions[(uniform() * fractions.len() as f64) as usize]
                    } else {
                        0.02 + 0.96 * uniform()
                    };
                    if taken.iter().all(|t| (t - r).abs() > 0.01) {
                        taken.push(r);
                        break r;
                    }
                };
                let device = if uniform() < 0.5 {
                    Device::Tmd {
                        mass_ratio: 0.01 + 0.05 * uniform(),
                        freq_ratio: 0.8 + 0.4 * uniform(),
                        damping_ratio: 0.02 + 0.2 * uniform(),
                    }
                } else {
                    Device::Viscous {
                        coef: 0.05 + 2.0 * uniform(),
                    }
                };
                (r, device)
            })
            .collect();
        let networks = devices
            .iter()
            .map(|&(r, d)| match d {
                Device::Tmd {
                    mass_ratio,
                    freq_ratio,
                    damping_ratio,
                } => (r, Network::tmd(mass_ratio, freq_ratio, damping_ratio)),
                Device::Viscous { coef } => (r, Network::Dashpot(coef)),
                _ => unreachable!("drawn above"),
            })
            .collect();
        let system = System::new(lambda2, 0.0, networks).unwrap();
        let spectrum = crate::roots::solve_modes(&system, 6);
        for n in 1..=6 {
            let Some(s) = spectrum.cable(n).and_then(|m| m.s) else {
                continue;
            };
            for m in device_motions(&system, s) {
                assert!(
                    m.participation <= 1.0 + 1e-12,
                    "case {case} mode {n}: {m:?}"
                );
            }
        }
        // A bare mode with every device at one of its nodes.
        for n in 2..=8usize {
            let nodes = devices.iter().all(|(r, _)| (r * n as f64).fract() == 0.0);
            if !nodes || (lambda2 > 0.0 && n % 2 == 1) {
                continue;
            }
            let s = C::new(0.0, n as f64);
            let f = system.characteristic(s).f.abs();
            assert!(f < 1e-9, "case {case}: F({n}i) = {f}");
            for m in device_motions(&system, s) {
                assert!(m.participation < 1e-9, "case {case} mode {n}: {m:?}");
                assert!(
                    m.stroke < 1e-9 && m.force < 1e-9,
                    "case {case} mode {n}: {m:?}"
                );
            }
            node_modes += 1;
        }
        // Independent fields.
        let roots: Vec<C> = (1..=4)
            .filter_map(|n| spectrum.cable(n).and_then(|m| m.s))
            .collect();
        if p == 1 {
            let (r, device) = devices[0];
            let sys = Closed::new(CableModel::with_bending(lambda2, None).unwrap(), device, r);
            for &s in &roots {
                let m = device_motions(&system, s)[0];
                let want = device_participation(&sys, s);
                assert!(
                    (m.participation - want).abs() < 1e-7,
                    "case {case} at {s:?}: {m:?} vs {want}"
                );
            }
        } else if lambda2 == 0.0 {
            let beam = system.clone().with_bending(1e5, Ends::Hinged).unwrap();
            for &s in &roots {
                // The beam's root beside the string's.
                let sb = crate::roots::newton(
                    &beam,
                    s,
                    &crate::roots::Deflation::none(),
                    &crate::roots::NewtonOptions::reference(),
                );
                assert!(sb.converged, "case {case}: the beam's root near {s:?}");
                for (a, b) in device_motions(&system, s)
                    .iter()
                    .zip(device_motions(&beam, sb.s))
                {
                    assert!(
                        (a.participation - b.participation).abs() < 1e-3,
                        "case {case} at {s:?}: {a:?} vs {b:?}"
                    );
                }
            }
        }
    }
    assert!(node_modes > 10, "{node_modes}");
}

/// The hinged tensioned beam's sine Galerkin model with point devices: the sines are its
/// own modes (stiffness λ_k = (kπ)² + (kπ)⁴/ξ²), so the devices' coupling is the only
/// approximation; with N terms the point-force error falls like 1/N³. Returns
/// (1/2)(λ_k + κ²) per k and the sines at the device points.
fn hinged_galerkin(kappa2: C, xi: f64, r: &[f64], n: usize) -> (Vec<C>, Vec<Vec<f64>>) {
    let pi = std::f64::consts::PI;
    let diag = (1..=n)
        .map(|k| {
            let kp = k as f64 * pi;
            (kappa2 + kp * kp + kp.powi(4) / (xi * xi)).scale(0.5)
        })
        .collect();
    let sines = r
        .iter()
        .map(|&x| (1..=n).map(|k| (k as f64 * pi * x).sin()).collect())
        .collect();
    (diag, sines)
}

/// The p×p matrix M = I + G·diag(Z) of the Galerkin model at the device points (G_ij =
/// Σ_k φ_k(r_i)φ_k(r_j)/d_k) and the load's displacements there, g_i = Σ_k φ_k(r_i)·b_k/d_k
/// (b_k = ∫φ_k): M·v(r) = g.
fn galerkin_point_system(diag: &[C], sines: &[Vec<f64>], z: &[C]) -> (Vec<Vec<C>>, Vec<C>) {
    let p = sines.len();
    let mut m = vec![vec![C::zero(); p]; p];
    let mut g_load = vec![C::zero(); p];
    for (k0, d) in diag.iter().enumerate() {
        let inv = d.recip();
        for i in 0..p {
            g_load[i] += inv.scale(sines[i][k0] * sine_load(k0 + 1));
            for j in 0..p {
                m[i][j] += inv.scale(sines[i][k0] * sines[j][k0]) * z[j];
            }
        }
    }
    for (i, row) in m.iter_mut().enumerate() {
        row[i] += C::one();
    }
    (m, g_load)
}

/// ∫₀¹ sin(kπx) dx: 2/(kπ) for odd k, 0 for even.
fn sine_load(k: usize) -> f64 {
    if k.is_multiple_of(2) {
        0.0
    } else {
        2.0 / (k as f64 * std::f64::consts::PI)
    }
}

fn to_matrix(m: &[Vec<C>]) -> nalgebra::DMatrix<nalgebra::Complex<f64>> {
    let p = m.len();
    nalgebra::DMatrix::from_fn(p, p, |i, j| nalgebra::Complex::new(m[i][j].re, m[i][j].im))
}

#[test]
fn several_devices_on_the_hinged_beam_agree_with_its_sine_galerkin_model() {
    // Response at mid-span and the devices' motions in the modes, from the beam's pieces
    // (beam_field.rs), against the sine Galerkin model (an independent discretisation):
    // v = Σ a_k sin(kπx) with (λ_k + κ²)/2·a_k + Σ_j Z_j φ_k(r_j)·v(r_j) = ∫φ_k.
    use crate::model::beam::Ends;
    use crate::model::network::Network;
    let pi = std::f64::consts::PI;
    let n = 4000;
    let sets = [
        vec![
            (0.03, Network::viscous(2.0, None, None)),
            (0.4, Network::tmd(0.02, 0.97, 0.08)),
        ],
        vec![
            (0.05, Network::viscous(1.0, Some(3.0), None)),
            (0.3, Network::tmd(0.01, 1.9, 0.1)),
            (0.96, Network::viscous(4.0, None, Some(50.0))),
        ],
    ];
    // ξ = 60 with intrinsic damping c̄ = 0.05 (κ² = π²(S² + c̄S) in both).
    for (xi, c_bar) in [(20.0, 0.0), (60.0, 0.0), (60.0, 0.05)] {
        for set in &sets {
            let system = System::new(0.0, c_bar, set.clone())
                .unwrap()
                .with_bending(xi, Ends::Hinged)
                .unwrap();
            let r: Vec<f64> = system.devices.iter().map(|d| d.position).collect();
            let terms = |s: C| -> Vec<C> {
                system
                    .devices
                    .iter()
                    .map(|d| s.scale(pi) * d.ratio.x(s))
                    .collect()
            };
            for freq in [0.5, 0.97, 1.6, 2.3] {
                let s = C::new(0.0, freq);
                let kappa2 = (s * s + s.scale(c_bar)).scale(pi * pi);
                let (diag, sines) = hinged_galerkin(kappa2, xi, &r, n);
                let z = terms(s);
                let (m, g_load) = galerkin_point_system(&diag, &sines, &z);
                // v(r) = g_load − G·Z·v(r): solve for v at the devices, then mid-span.
                let rhs = nalgebra::DVector::from_iterator(
                    r.len(),
                    g_load.iter().map(|g| nalgebra::Complex::new(g.re, g.im)),
                );
                let y = to_matrix(&m).lu().solve(&rhs).unwrap();
                let mut mid = C::zero();
                for (k0, d) in diag.iter().enumerate() {
                    let k = k0 + 1;
                    let load = sine_load(k);
                    let mut force = C::zero();
                    for j in 0..r.len() {
                        force += z[j] * C::new(y[j].re, y[j].im).scale(sines[j][k0]);
                    }
                    mid += ((C::real(load) - force) / *d).scale((k as f64 * pi * 0.5).sin());
                }
                let ours = system.midspan(freq, c_bar);
                assert!(
                    (ours - mid).abs() < 1e-8 * mid.abs(),
                    "ξ {xi} {} devices ω {freq}: {ours:?} vs {mid:?}",
                    r.len()
                );
            }
            // The modes: the Galerkin point matrix is singular at the system's roots, and
            // its null vector is the devices' displacements.
            let spectrum = crate::roots::solve_modes(&system, 3);
            assert!(spectrum.verified);
            for mode in 1..=3 {
                let s = spectrum.cable(mode).unwrap().s.unwrap();
                let kappa2 = (s * s + s.scale(c_bar)).scale(pi * pi);
                let (diag, sines) = hinged_galerkin(kappa2, xi, &r, n);
                let z = terms(s);
                let (m, _) = galerkin_point_system(&diag, &sines, &z);
                let svd = to_matrix(&m).svd(false, true);
                let (k, smallest) = svd
                    .singular_values
                    .iter()
                    .enumerate()
                    .min_by(|a, b| a.1.total_cmp(b.1))
                    .unwrap();
                let largest = svd.singular_values.max();
                assert!(
                    smallest / largest < 1e-7,
                    "ξ {xi} mode {mode}: σ_min {smallest}"
                );
                let null: Vec<C> = (0..r.len())
                    .map(|j| {
                        let v = svd.v_t.as_ref().unwrap()[(k, j)].conj();
                        C::new(v.re, v.im)
                    })
                    .collect();
                let motions = device_motions(&system, s);
                // Ratios to the device that moves most (motions are by index as given,
                // the null vector in device order: the sets are given in position order).
                let top = (0..r.len())
                    .max_by(|&a, &b| null[a].abs().total_cmp(&null[b].abs()))
                    .unwrap();
                for j in 0..r.len() {
                    let want = null[j].abs() / null[top].abs();
                    let got = motions[j].participation / motions[top].participation;
                    assert!(
                        (got - want).abs() < 1e-8,
                        "ξ {xi} mode {mode} device {j}: {got} vs {want}"
                    );
                    let force = (z[j] * null[j]).abs() / null[top].abs();
                    let got = motions[j].force / motions[top].participation;
                    assert!(
                        (got - force).abs() < 1e-8 * (1.0 + force),
                        "ξ {xi} mode {mode} device {j} force: {got} vs {force}"
                    );
                }
            }
        }
    }
}

fn tmd(position: f64) -> Closed<f64> {
    Closed::new(
        CableModel::Taut,
        Device::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 1.0,
            damping_ratio: 0.1,
        },
        position,
    )
}

#[test]
fn the_beam_s_free_field_by_lu_is_its_smallest_singular_vector() {
    use crate::model::beam::Ends;
    use crate::roots::solve_modes;
    let mut compared = 0;
    for (xi, ends, position) in [
        (10.0, Ends::Clamped, 0.3),
        (80.0, Ends::Hinged, 0.05),
        (400.0, Ends::Clamped, 0.5),
    ] {
        let sys = Closed::new(
            CableModel::Beam { xi, ends },
            Device::Tmd {
                mass_ratio: 0.02,
                freq_ratio: 1.0,
                damping_ratio: 0.1,
            },
            position,
        );
        for m in solve_modes(&sys, 4).modes.iter() {
            let Some(s) = m.s else { continue };
            let zd = device_term(&sys.device, s);
            let (lu, svd) = (
                BeamField::free(s, zd, position, xi, ends),
                BeamField::free_by_svd(s, zd, position, xi, ends),
            );
            // Same shape up to a complex factor: compare at 41 stations after fixing the
            // factor at the largest station.
            let (a, b) = (lu.stations(40), svd.stations(40));
            let k = (0..=40)
                .max_by(|&i, &j| b[i].abs().total_cmp(&b[j].abs()))
                .unwrap();
            let f = b[k] / a[k];
            for i in 0..=40 {
                assert!(
                    (a[i] * f - b[i]).abs() <= 1e-7 * b[k].abs(),
                    "ξ = {xi}, S = {s:?}, station {i}: {:?} vs {:?}",
                    a[i] * f,
                    b[i]
                );
            }
            compared += 1;
        }
    }
    assert!(compared >= 12, "{compared}");
}

#[test]
fn static_limit_is_f_l2_over_8t() {
    // At ω/ω0 = 1e-3 the dynamic correction is of order 1e-6 relative.
    for model in [CableModel::Taut, CableModel::Sag { lambda2: 1e-9 }] {
        let sys = Closed::new(model, Device::None, 0.3);
        let v = midspan_response(&sys, 1e-3, 0.0);
        assert!((v.re - 0.125).abs() < 1e-6 && v.im.abs() < 1e-9, "{v:?}");
    }
    // Sag stiffens the cable against a uniform load: λ² → ∞ leaves almost nothing.
    let stiff = Closed::new(CableModel::Sag { lambda2: 1e6 }, Device::None, 0.3);
    assert!(midspan_response(&stiff, 1e-3, 0.0).abs() < 1e-4);
}

#[test]
fn section_6_5_peaks_of_the_mid_span_tmd() {
    // Dissertation §6.5: μ = 0.02, η = 0.1, ν = 1, c̄ = 0.01 at mid-span: the device cuts
    // the peak to 9.12 % and splits it at 58.38 and 69.30 rad/s of ω1 = 64.01 rad/s.
    let r = first_mode_response(&tmd(0.5), 0.01);
    assert!(
        (r.peak_ratio - 0.0912).abs() < 0.003,
        "peak ratio {}",
        r.peak_ratio
    );
    let freqs: Vec<f64> = r.peaks.iter().map(|p| p.freq).collect();
    assert_eq!(freqs.len(), 2, "{freqs:?}");
    assert!(
        (freqs[0] - 58.38 / 64.01).abs() < 0.005 && (freqs[1] - 69.30 / 64.01).abs() < 0.005,
        "{freqs:?}"
    );
    assert!((r.bare.freq - 1.0).abs() < 1e-3);
}

#[test]
fn mode_shapes_agree_with_the_galerkin_eigenvectors_at_the_device() {
    // v(r1)/max|v| of a sagging cable's first mode with a TMD, against the Galerkin model's
    // eigenvector (independent discretisation).
    use crate::roots::solve_modes;
    let sys = Closed::new(
        CableModel::Sag { lambda2: 5.0 },
        Device::Tmd {
            mass_ratio: 0.02,
            freq_ratio: 1.2,
            damping_ratio: 0.15,
        },
        0.3,
    );
    let s = solve_modes(&sys, 3).cable(1).unwrap().s.unwrap();
    let shape = mode_shape(&sys, s, 1000);
    let at_device = shape[300].abs();
    assert!((device_participation(&sys, s) - at_device).abs() < 1e-12);
    let reference = crate::model::galerkin::galerkin_mode_ratio(&sys, s, 160, 0.3);
    assert!(
        (at_device - reference).abs() < 1e-4,
        "{at_device} vs {reference}"
    );
}

#[test]
fn response_agrees_with_the_galerkin_model() {
    // Complex mid-span response across the first two modes' band, TMD on a sagging cable
    // and dashpot on a taut one, against the independent Galerkin discretisation.
    let systems = [
        Closed::new(
            CableModel::Sag { lambda2: 3.0 },
            Device::Tmd {
                mass_ratio: 0.03,
                freq_ratio: 1.1,
                damping_ratio: 0.12,
            },
            0.35,
        ),
        Closed::new(CableModel::Taut, Device::Viscous { coef: 0.8 }, 0.05),
    ];
    for sys in &systems {
        for i in 1..=60 {
            let w = 0.05 * i as f64;
            let closed = midspan_response(sys, w, 0.01);
            let galerkin = crate::model::galerkin::galerkin_midspan_response(sys, w, 0.01, 200);
            let err = (closed - galerkin).abs() / closed.abs().max(1e-3);
            assert!(err < 1e-5, "ω/ω0 = {w}: {closed:?} vs {galerkin:?}");
        }
    }
}

#[test]
fn mode_shape_of_a_bare_mode_is_a_sine() {
    let sys = Closed::new(CableModel::Taut, Device::None, 0.3);
    let shape = mode_shape(&sys, C::new(0.0, 2.0), 100);
    for (i, v) in shape.iter().enumerate() {
        let expect = (2.0 * std::f64::consts::PI * i as f64 / 100.0).sin().abs();
        assert!(
            (v.abs() - expect).abs() < 1e-6,
            "ξ = {}: {} vs {expect}",
            i as f64 / 100.0,
            v.abs()
        );
    }
}
