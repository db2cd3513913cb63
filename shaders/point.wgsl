// The per-point solver of a sweep. Mirrors optimizer/roots/newton.rs (newton, newton_batch)
// and optimizer/sweep/point.rs function by function; SLOTS = N + 2 + MAX_EXTRA is the
// run's capacity (Rust uses MAX_ROOTS for every N). Where Rust marks an empty slot with NaN,
// the kernel keeps a bit mask (`valid`): WGSL lets drivers assume NaN never occurs.

alias Slots = array<cx, SLOTS>;

struct NewtonOutcome {
    s: cx,
    converged: bool,
    iterations: u32,
}

// Mirrors newton::clip_step.
fn clip_step(step: cx, length2: real) -> cx {
    return step * (NEWTON_MAX_STEP / sqrt(length2));
}

// Newton on F(S)/(S^zero_mult · Π(S − found_i)) (mirrors newton::newton with a Deflation).
fn newton_deflated(sys: Sys, seed: cx, found: ptr<function, Slots>, n_found: u32, zero_mult: real) -> NewtonOutcome {
    var s = seed;
    let max_step2 = NEWTON_MAX_STEP * NEWTON_MAX_STEP;
    let tol2 = NEWTON_TOL * NEWTON_TOL;
    var out: NewtonOutcome;
    out.converged = false;
    out.iterations = NEWTON_MAX_ITER;
    for (var iteration = 1u; iteration <= NEWTON_MAX_ITER; iteration++) {
        let v = characteristic(sys, s);
        if (v.f.x == 0.0 && v.f.y == 0.0) {
            out.converged = true;
            out.iterations = iteration;
            break;
        }
        var log_derivative = c_div(v.df, v.f);
        for (var i = 0u; i < n_found; i++) {
            log_derivative -= c_fast_recip(s - (*found)[i]);
        }
        if (zero_mult > 0.0) {
            log_derivative -= c_fast_recip(s) * zero_mult;
        }
        var step = -c_fast_recip(log_derivative);
        if (!c_is_finite(step)) {
            break;
        }
        let length2 = c_norm_sqr(step);
        if (length2 > max_step2) {
            step = clip_step(step, length2);
        }
        s += step;
        if (length2 <= tol2 * max(c_norm_sqr(s), 1.0)) {
            out.converged = true;
            out.iterations = iteration;
            break;
        }
    }
    out.s = s;
    return out;
}

// Plain Newton on slots first..count in lockstep (mirrors newton::newton_batch).
// Returns (converged mask, iterations).
fn newton_batch(sys: Sys, seeds: ptr<function, Slots>, first: u32, count: u32) -> vec2<u32> {
    let max_step2 = NEWTON_MAX_STEP * NEWTON_MAX_STEP;
    let tol2 = NEWTON_TOL * NEWTON_TOL;
    var pending = ((1u << count) - 1u) & ~((1u << first) - 1u);
    var converged = 0u;
    var iterations = 0u;
    for (var it = 0u; it < NEWTON_MAX_ITER; it++) {
        if (pending == 0u) {
            break;
        }
        for (var k = first; k < count; k++) {
            if ((pending & (1u << k)) == 0u) {
                continue;
            }
            iterations += 1u;
            let s = (*seeds)[k];
            let v = characteristic(sys, s);
            var step = -c_fast_div(v.f, v.df);
            if (!c_is_finite(step)) {
                pending &= ~(1u << k);
                continue;
            }
            let length2 = c_norm_sqr(step);
            if (length2 > max_step2) {
                step = clip_step(step, length2);
            }
            let next = s + step;
            (*seeds)[k] = next;
            if (length2 <= tol2 * max(c_norm_sqr(next), 1.0)) {
                pending &= ~(1u << k);
                converged |= 1u << k;
            }
        }
    }
    return vec2<u32>(converged, iterations);
}

// Mirrors point::zero_multiplicity.
fn zero_multiplicity(sys: Sys) -> real {
    return select(real(1.0), real(4.0), sys.sag);
}

// Mirrors point::damper_seed.
fn damper_seed(sys: Sys) -> cx {
    if (!sys.tmd) {
        return cx(0.0, 1.0);
    }
    if (sys.eta < 1.0) {
        return cx(-sys.eta * sys.nu, sys.nu * sqrt(1.0 - sys.eta * sys.eta));
    }
    return cx(sys.nu * (-sys.eta + sqrt(sys.eta * sys.eta - 1.0)), 0.0);
}

struct Pair {
    ok: bool,
    lower: cx,
    upper: cx,
}

// Mirrors point::pair_seeds.
fn pair_seeds(sys: Sys, omega: real) -> Pair {
    var out: Pair;
    out.ok = false;
    let jw = cx(0.0, omega);
    let t = system_terms(sys, jw);
    let kappa = c_div(t.tn, t.dtd);
    let a1 = 2.0 * sys.eta * sys.nu;
    let a0 = sys.nu * sys.nu;
    let mu_pi = sys.mu * PI;
    let k2 = kappa * (mu_pi * a1);
    let k1 = kappa * (mu_pi * a0);
    let c2 = k2 + cx(a1, 0.0) - jw;
    let c1 = k1 + cx(a0, 0.0) - jw * a1;
    let c0 = -(jw * a0);
    var a: cx;
    if (sys.eta < 1.0) {
        a = cx(-sys.eta * sys.nu, -sys.nu * sqrt(1.0 - sys.eta * sys.eta));
    } else {
        a = cx(-sys.nu * (sys.eta + sqrt(sys.eta * sys.eta - 1.0)), 0.0);
    }
    for (var i = 0u; i < 10u; i++) {
        let p = c_mul(c_mul(a + c2, a) + c1, a) + c0;
        let dp = c_mul(a * 3.0 + c2 * 2.0, a) + c1;
        a += -c_div(p, dp);
    }
    let b1 = c2 + a;
    let b0 = c1 + c_mul(a, b1);
    let root = c_sqrt(c_mul(b1, b1) - b0 * 4.0);
    let x = (-b1 + root) * 0.5;
    let y = (-b1 - root) * 0.5;
    if (x.y >= y.y) {
        out.upper = x;
        out.lower = y;
    } else {
        out.upper = y;
        out.lower = x;
    }
    out.ok = c_is_finite(out.upper) && c_is_finite(out.lower);
    return out;
}

struct MaybeCx {
    ok: bool,
    s: cx,
}

// Mirrors point::far_field_seed.
fn far_field_seed(sys: Sys) -> MaybeCx {
    var out: MaybeCx;
    out.ok = false;
    if (!sys.tmd) {
        return out;
    }
    let mu_pi = sys.mu * PI;
    let a = 2.0 * mu_pi * sys.eta * sys.nu - 2.0;
    let b = mu_pi * sys.nu * sys.nu - 4.0 * sys.eta * sys.nu;
    let c = -(2.0 * sys.nu * sys.nu);
    var root: cx;
    if (abs(a) < 1e-6) {
        root = cx(-c / b, 0.0);
    } else {
        let disc = c_sqrt(cx(b * b - 4.0 * a * c, 0.0));
        let x = (cx(-b, 0.0) + disc) * (0.5 / a);
        let y = (cx(-b, 0.0) - disc) * (0.5 / a);
        root = select(y, x, x.y >= y.y);
    }
    out.s = root;
    out.ok = c_is_finite(root) && root.x < -0.2;
    return out;
}

// Mirrors point::damper_is_light.
fn damper_is_light(sys: Sys) -> bool {
    return sys.tmd && sys.eta <= 0.3;
}

// Mirrors point::taut_first_order_seeds (slots 1..count).
fn taut_first_order_seeds(sys: Sys, seeds: ptr<function, Slots>, count: u32) {
    let sc = r_sincos(PI * sys.position);
    var prev = real(0.0);
    var cur = sc.x;
    for (var k = 1u; k < count; k++) {
        let jn = cx(0.0, real(k));
        let z = device_impedance(sys, jn);
        let x = c_fast_div(z.n, z.d);
        let correction = x * (cur * cur / PI);
        if (c_is_finite(correction)) {
            (*seeds)[k] = jn - correction;
        }
        let next = 2.0 * sc.y * cur - prev;
        prev = cur;
        cur = next;
    }
}

struct PointRoots {
    roots: Slots,
    valid: u32,      // bit k set when roots[k] holds a root (Rust: not NaN)
    count: u32,
    status: u32,
    iterations: u32,
}

// The run's bare-cable frequencies for this point's λ² (buffer `bare`, N + 1 values).
fn bare_freq(bare_base: u32, k: u32) -> real {
    return bare[bare_base + k];
}

fn off_axis(p: cx) -> bool {
    return abs(p.y) > REAL_AXIS_TOL * c_abs(p);
}

// The previous points' roots along the fastest axis (mirrors point::Warm): `history` counts
// the warm-startable predecessors (0, 1, 2+).
struct Warm {
    history: u32,
    prev_valid: u32,
    prev2_valid: u32,
}

fn has_bit(mask: u32, k: u32) -> bool {
    return ((mask >> k) & 1u) != 0u;
}

// Mirrors point::seed_of.
fn seed_of(sys: Sys, bare_base: u32, k: u32, warm: Warm, prev: ptr<function, Slots>, prev2: ptr<function, Slots>) -> cx {
    if (warm.history > 0u && has_bit(warm.prev_valid, k)) {
        let p = (*prev)[k];
        if (!off_axis(p)) {
            return cx(p.x, 0.05 * max(c_abs(p), 0.1));
        }
        if (warm.history > 1u && has_bit(warm.prev2_valid, k) && off_axis((*prev2)[k])) {
            return p * 2.0 - (*prev2)[k];
        }
        return p;
    }
    if (k == 0u) {
        return damper_seed(sys);
    }
    return cx(0.0, bare_freq(bare_base, k - 1u));
}

fn fold_upper(s: cx) -> cx {
    return select(s, c_conj(s), s.y < 0.0);
}

// Mirrors the `accept` closure of point::solve_point_from.
fn accept_root(s: cx, found: ptr<function, Slots>, n_found: u32) -> bool {
    if (!c_is_finite(s) || c_norm_sqr(s) <= 1e-6) {
        return false;
    }
    let t = NEWTON_TOL * 100.0;
    let dup_tol2 = t * t;
    let scale2 = max(c_norm_sqr(s), 1.0);
    for (var i = 0u; i < n_found; i++) {
        if (c_norm_sqr((*found)[i] - s) <= dup_tol2 * scale2) {
            return false;
        }
    }
    return true;
}

// Mirrors point::solve_point_from.
fn solve_point_from(sys: Sys, bare_base: u32, warm: Warm, prev: ptr<function, Slots>, prev2: ptr<function, Slots>) -> PointRoots {
    let count = MODES + 2u;
    var out: PointRoots;
    for (var k = 0u; k < SLOTS; k++) {
        out.roots[k] = cx(0.0, 0.0);
    }
    out.valid = 0u;
    out.count = count;
    out.status = STATUS_OK;
    out.iterations = 0u;
    let zero = zero_multiplicity(sys);
    let first = select(1u, 0u, sys.tmd);

    var iterates: Slots;
    for (var k = first; k < count; k++) {
        iterates[k] = seed_of(sys, bare_base, k, warm, prev, prev2);
    }
    var seeds = iterates;
    if (warm.history == 0u && !sys.sag) {
        taut_first_order_seeds(sys, &iterates, count);
    }
    if (warm.history == 0u && damper_is_light(sys)) {
        let aim = iterates[0].y;
        var nearest = 1u;
        for (var k = 2u; k < count; k++) {
            if (abs(bare_freq(bare_base, k - 1u) - aim) < abs(bare_freq(bare_base, nearest - 1u) - aim)) {
                nearest = k;
            }
        }
        let pair = pair_seeds(sys, bare_freq(bare_base, nearest - 1u));
        if (pair.ok) {
            iterates[0] = pair.lower;
            iterates[nearest] = pair.upper;
        }
    }
    let batch = newton_batch(sys, &iterates, first, count);
    out.iterations += batch.y;

    var found: Slots;
    var n_found = 0u;
    for (var k = first; k < count; k++) {
        var s = fold_upper(iterates[k]);
        var ok = (batch.x & (1u << k)) != 0u && accept_root(s, &found, n_found);
        if (!ok) {
            let r = newton_deflated(sys, seeds[k], &found, n_found, zero);
            out.iterations += r.iterations;
            s = fold_upper(r.s);
            ok = r.converged && accept_root(s, &found, n_found);
        }
        if (ok) {
            out.roots[k] = s;
            out.valid |= 1u << k;
            found[n_found] = s;
            n_found += 1u;
        } else if (out.status == STATUS_OK) {
            out.status = STATUS_FAILED + k;
        }
    }
    if (sys.tmd) {
        complete_heavy_tmd(sys, &found, &n_found, &out);
    }
    return out;
}

// Mirrors point::solve_point.
fn solve_point(sys: Sys, bare_base: u32, warm: Warm, prev: ptr<function, Slots>, prev2: ptr<function, Slots>) -> PointRoots {
    let out = solve_point_from(sys, bare_base, warm, prev, prev2);
    if (warm.history > 0u && out.status != STATUS_OK) {
        var cold = solve_point_from(sys, bare_base, Warm(0u, 0u, 0u), prev, prev2);
        cold.iterations += out.iterations;
        return cold;
    }
    return out;
}

fn beta_abs(sys: Sys, z: cx) -> real {
    return amplitude_ratio_abs(sys, z);
}

// Mirrors point::complete_heavy_tmd.
fn complete_heavy_tmd(sys: Sys, found: ptr<function, Slots>, n_found: ptr<function, u32>, out: ptr<function, PointRoots>) {
    let far = far_field_seed(sys);
    let heavy = sys.eta >= HEAVY_DAMPING;
    if (!far.ok && !heavy) {
        return;
    }
    var top = real(0.0);
    for (var i = 0u; i < *n_found; i++) {
        top = max(top, (*found)[i].y);
    }
    let own = damper_seed(sys);
    var candidates = array<cx, 3>(own, own, own);
    var n_candidates = 1u;
    if (far.ok) {
        candidates[1] = far.s;
        candidates[2] = (far.s + own) * 0.5;
        n_candidates = 3u;
    }
    for (var c = 0u; c < n_candidates; c++) {
        let seed = candidates[c];
        var near = false;
        for (var i = 0u; i < *n_found; i++) {
            if (c_norm_sqr((*found)[i] - seed) < 0.01) {
                near = true;
            }
        }
        if ((*out).count >= SLOTS || near) {
            continue;
        }
        let r = newton_deflated(sys, seed, found, *n_found, zero_multiplicity(sys));
        (*out).iterations += r.iterations;
        var s = fold_upper(r.s);
        if (abs(s.y) <= REAL_AXIS_TOL * c_abs(s)) {
            s = cx(s.x, 0.0);
        }
        var best = real(0.0);
        for (var i = 0u; i < *n_found; i++) {
            best = max(best, beta_abs(sys, (*found)[i]));
        }
        let keep = s.y < top || s.y == 0.0 || beta_abs(sys, s) > best;
        if (r.converged && accept_root(s, found, *n_found) && keep) {
            (*out).roots[(*out).count] = s;
            (*out).valid |= 1u << (*out).count;
            (*out).count += 1u;
            (*found)[*n_found] = s;
            *n_found += 1u;
        }
    }
    if (heavy) {
        scan_real_axis(sys, found, n_found, out);
    }
}

// Mirrors point::scan_real_axis.
fn scan_real_axis(sys: Sys, found: ptr<function, Slots>, n_found: ptr<function, u32>, out: ptr<function, PointRoots>) {
    let samples = 16u;
    let lo = max(sys.nu * 0.02, 1e-3);
    let hi = sys.nu * 4.0 * (1.0 + sys.eta);
    var x_prev = lo;
    var f_prev = characteristic(sys, cx(-lo, 0.0)).f.x;
    for (var i = 1u; i < samples; i++) {
        let u = real(i) / real(samples - 1u);
        let x = lo + (hi - lo) * u * u;
        let fx = characteristic(sys, cx(-x, 0.0)).f.x;
        if ((fx > 0.0) != (f_prev > 0.0) && (*out).count < SLOTS) {
            var a = x_prev;
            var b = x;
            var fa = f_prev;
            var t = (a + b) * 0.5;
            for (var it = 0u; it < 40u; it++) {
                let v = characteristic(sys, cx(-t, 0.0));
                (*out).iterations += 1u;
                let ft = v.f.x;
                if ((ft > 0.0) == (fa > 0.0)) {
                    a = t;
                    fa = ft;
                } else {
                    b = t;
                }
                let newton = t + ft / v.df.x;
                let next = select((a + b) * 0.5, newton, newton > a && newton < b);
                let done = abs(next - t) <= NEWTON_TOL * max(t, 1.0);
                t = next;
                if (done) {
                    break;
                }
            }
            let s = cx(-t, 0.0);
            let tol2 = NEWTON_TOL * NEWTON_TOL * 1e4;
            var known = false;
            for (var j = 0u; j < *n_found; j++) {
                if (c_norm_sqr((*found)[j] - s) <= tol2 * max(c_norm_sqr(s), 1.0)) {
                    known = true;
                }
            }
            if (!known) {
                (*out).roots[(*out).count] = s;
                (*out).valid |= 1u << (*out).count;
                (*out).count += 1u;
                (*found)[*n_found] = s;
                *n_found += 1u;
            }
        }
        x_prev = x;
        f_prev = fx;
    }
}

struct PointModes {
    zeta: array<real, MODE_VALUES>,
    freq: array<real, MODE_VALUES>,
    valid: u32,      // bit k set when zeta[k], freq[k] hold a value (Rust: not NaN)
    status: u32,
}

fn is_real_root(s: cx) -> bool {
    return abs(s.y) <= REAL_AXIS_TOL * c_abs(s);
}

// Mirrors point::label_point.
fn label_point(sys: Sys, roots: ptr<function, PointRoots>) -> PointModes {
    var out: PointModes;
    for (var k = 0u; k < MODE_VALUES; k++) {
        out.zeta[k] = 0.0;
        out.freq[k] = 0.0;
    }
    out.valid = 0u;
    out.status = (*roots).status;
    let none = 0xffffffffu;
    var damper = none;
    if (sys.tmd) {
        var best = real(-1.0);
        for (var k = 0u; k < (*roots).count; k++) {
            let s = (*roots).roots[k];
            if (has_bit((*roots).valid, k) && is_real_root(s)) {
                damper = k;
                best = REAL_MAX;
                break;
            }
        }
        if (best < 0.0) {
            for (var k = 0u; k < (*roots).count; k++) {
                let s = (*roots).roots[k];
                if (!has_bit((*roots).valid, k)) {
                    continue;
                }
                let b = amplitude_ratio_abs(sys, s);
                if (b > best) {
                    best = b;
                    damper = k;
                }
            }
        }
        if (damper != none) {
            let s = (*roots).roots[damper];
            out.freq[0] = c_abs(s);
            out.zeta[0] = select(-s.x / out.freq[0], real(1.0), is_real_root(s));
            out.valid |= 1u;
        }
    }
    var order: array<u32, SLOTS>;
    var n = 0u;
    for (var k = 0u; k < (*roots).count; k++) {
        let s = (*roots).roots[k];
        if (k == damper || !has_bit((*roots).valid, k) || is_real_root(s)) {
            continue;
        }
        var j = n;
        while (j > 0u && (*roots).roots[order[j - 1u]].y > s.y) {
            order[j] = order[j - 1u];
            j -= 1u;
        }
        order[j] = k;
        n += 1u;
    }
    if (n < MODES && out.status == STATUS_OK) {
        out.status = STATUS_MISSING;
    }
    for (var m = 0u; m < min(MODES, n); m++) {
        let s = (*roots).roots[order[m]];
        out.freq[m + 1u] = c_abs(s);
        out.zeta[m + 1u] = -s.x / out.freq[m + 1u];
        out.valid |= 1u << (m + 1u);
    }
    return out;
}

// Mirrors point::objective_value; −∞ for a failed point.
fn objective_value(modes: ptr<function, PointModes>) -> f32 {
    let neg_inf = bitcast<f32>(0xff800000u);
    if ((*modes).status != STATUS_OK) {
        return neg_inf;
    }
    var acc = select(real(0.0), REAL_MAX, params.is_min != 0u);
    for (var k = 0u; k < MODE_VALUES; k++) {
        let w = real(params.weights[k]);
        if (w == 0.0) {
            continue;
        }
        if (!has_bit((*modes).valid, k)) {
            return neg_inf;
        }
        let z = (*modes).zeta[k];
        if (params.is_min != 0u) {
            acc = min(acc, z);
        } else {
            acc += w * z;
        }
    }
    return f32(acc);
}
