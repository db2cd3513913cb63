// Test entry points: the kernels' functions one at a time, each compared one-to-one with the
// Rust function it mirrors (optimizer/sweep/gpu/parity.rs, tests/gpu.rs). Not part of a
// sweep. Inputs and outputs are flat arrays of `real`, PARITY_*_IN and PARITY_*_OUT values
// per case (the strides come from the generated prelude of this module); integers travel as
// reals (exact below 2^24) or as two 16-bit halves.

@group(0) @binding(BINDING_PARITY_IN) var<storage, read> parity_in: array<real>;
@group(0) @binding(BINDING_PARITY_OUT) var<storage, read_write> parity_out: array<real>;

fn parity_cases(stride: u32) -> u32 {
    return arrayLength(&parity_in) / stride;
}

// A system from PARITY_SYS values: sag flag, c1, c2, r1, μ, ν, η, ξ_v, then the beam's ξ
// (0: no beam), its clamped flag, the dashpot beside the device (present flag, position, ξ)
// and the viscous damper's support stiffness (0: rigid).
fn parity_sys(base: u32) -> Sys {
    var sys: Sys;
    sys.sag = parity_in[base] != 0.0;
    sys.c1 = parity_in[base + 1u];
    sys.c2 = parity_in[base + 2u];
    sys.position = parity_in[base + 3u];
    sys.mu = parity_in[base + 4u];
    sys.nu = parity_in[base + 5u];
    sys.eta = parity_in[base + 6u];
    sys.xi = parity_in[base + 7u];
    sys.bending = parity_in[base + 8u];
    sys.beam = sys.bending != 0.0;
    sys.clamped = parity_in[base + 9u] != 0.0;
    sys.dashpot = parity_in[base + 10u] != 0.0;
    sys.dash_position = parity_in[base + 11u];
    sys.dash_coef = parity_in[base + 12u];
    sys.support = parity_in[base + 13u];
    return sys;
}

fn parity_cx(base: u32) -> cx {
    return cx(parity_in[base], parity_in[base + 1u]);
}

fn parity_u32(x: real) -> u32 {
    return u32(x);
}

// Writes a u32 as two 16-bit halves (high first).
fn parity_write_u32(at: u32, v: u32) {
    parity_out[at] = real(v >> PARITY_HALF_BITS);
    parity_out[at + 1u] = real(v & PARITY_HALF_MASK);
}

// The polynomial transcendentals: x → e^x, e^x − 1, sin x, cos x.
@compute @workgroup_size(WORKGROUP_SIZE)
fn parity_math(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= parity_cases(PARITY_MATH_IN)) {
        return;
    }
    let x = parity_in[i * PARITY_MATH_IN];
    let o = i * PARITY_MATH_OUT;
    parity_out[o] = r_exp(x);
    parity_out[o + 1u] = r_expm1(x);
    let sc = r_sincos(x);
    parity_out[o + 2u] = sc.x;
    parity_out[o + 3u] = sc.y;
}

// characteristic: (system, S) → (F, dF/dS).
@compute @workgroup_size(WORKGROUP_SIZE)
fn parity_characteristic(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= parity_cases(PARITY_CHAR_IN)) {
        return;
    }
    let base = i * PARITY_CHAR_IN;
    let v = characteristic(parity_sys(base), parity_cx(base + PARITY_SYS));
    let o = i * PARITY_CHAR_OUT;
    parity_out[o] = v.f.x;
    parity_out[o + 1u] = v.f.y;
    parity_out[o + 2u] = v.df.x;
    parity_out[o + 3u] = v.df.y;
}

// newton_deflated: (system, seed, zero multiplicity, iteration cap, found roots) →
// (root, converged, iterations).
@compute @workgroup_size(WORKGROUP_SIZE)
fn parity_newton(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= parity_cases(PARITY_NEWTON_IN)) {
        return;
    }
    let base = i * PARITY_NEWTON_IN;
    let sys = parity_sys(base);
    let seed = parity_cx(base + PARITY_SYS);
    let zero_mult = parity_in[base + PARITY_SYS + 2u];
    let max_iter = parity_u32(parity_in[base + PARITY_SYS + 3u]);
    let n_found = parity_u32(parity_in[base + PARITY_SYS + 4u]);
    var found: Slots;
    for (var k = 0u; k < SLOTS; k++) {
        found[k] = cx(0.0, 0.0);
        if (k < n_found) {
            found[k] = parity_cx(base + PARITY_SYS + 5u + 2u * k);
        }
    }
    let r = newton_deflated(sys, seed, &found, n_found, zero_mult, max_iter);
    let o = i * PARITY_NEWTON_OUT;
    parity_out[o] = r.s.x;
    parity_out[o + 1u] = r.s.y;
    parity_out[o + 2u] = select(real(0.0), real(1.0), r.converged);
    parity_out[o + 3u] = real(r.iterations);
}

// label_point: (system, count, valid mask, status, roots) → (ζ, |S| per mode index, valid
// mask, status).
@compute @workgroup_size(WORKGROUP_SIZE)
fn parity_label(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= parity_cases(PARITY_LABEL_IN)) {
        return;
    }
    let base = i * PARITY_LABEL_IN;
    var roots: PointRoots;
    roots.count = parity_u32(parity_in[base + PARITY_SYS]);
    roots.valid = parity_u32(parity_in[base + PARITY_SYS + 1u]);
    roots.status = parity_u32(parity_in[base + PARITY_SYS + 2u]);
    roots.iterations = 0u;
    for (var k = 0u; k < SLOTS; k++) {
        roots.roots[k] = parity_cx(base + PARITY_SYS + 3u + 2u * k);
    }
    var modes = label_point(parity_sys(base), &roots);
    let o = i * PARITY_LABEL_OUT;
    for (var k = 0u; k < MODE_VALUES; k++) {
        parity_out[o + 2u * k] = modes.zeta[k];
        parity_out[o + 2u * k + 1u] = modes.freq[k];
    }
    parity_out[o + 2u * MODE_VALUES] = real(modes.valid);
    parity_out[o + 2u * MODE_VALUES + 1u] = real(modes.status);
}

// run_of (thread, threads), ordered_bits (x), hash32 (x) and scale_to (hash32(x), n): the
// integer helpers of sweep.wgsl.
@compute @workgroup_size(WORKGROUP_SIZE)
fn parity_integers(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= parity_cases(PARITY_INT_IN)) {
        return;
    }
    let base = i * PARITY_INT_IN;
    let thread = parity_u32(parity_in[base]);
    let threads = parity_u32(parity_in[base + 1u]);
    let x = (parity_u32(parity_in[base + 2u]) << PARITY_HALF_BITS) | parity_u32(parity_in[base + 3u]);
    let n = parity_u32(parity_in[base + 4u]);
    let o = i * PARITY_INT_OUT;
    parity_out[o] = real(run_of(thread, threads));
    parity_write_u32(o + 1u, ordered_bits(f32(parity_in[base + 5u])));
    parity_write_u32(o + 3u, hash32(x));
    parity_out[o + 5u] = real(scale_to(hash32(x), n));
}
