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
fn newton_deflated(sys: Sys, seed: cx, found: ptr<function, Slots>, n_found: u32, zero_mult: real, max_iter: u32) -> NewtonOutcome {
    var s = seed;
    let max_step2 = NEWTON_MAX_STEP * NEWTON_MAX_STEP;
    let tol2 = NEWTON_TOL * NEWTON_TOL;
    var out: NewtonOutcome;
    out.converged = false;
    out.iterations = max_iter;
    for (var iteration = 1u; iteration <= max_iter; iteration++) {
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

// One slot's plain Newton chain in newton_batch.
struct Chain {
    s: cx,
    running: bool,
}

// One plain Newton step of a running chain with the evaluation `v` at its iterate (the step
// of newton::newton_batch); the chain stops once it converged, or unconverged where the step
// is not finite or `degenerate` (a beam's degenerate point: v is not accurate there).
// Returns whether it converged.
fn chain_step(c: ptr<function, Chain>, v: CharValue, degenerate: bool) -> bool {
    let max_step2 = NEWTON_MAX_STEP * NEWTON_MAX_STEP;
    let tol2 = NEWTON_TOL * NEWTON_TOL;
    var step = -c_fast_div(v.f, v.df);
    let finite = c_is_finite(step) && !degenerate;
    let length2 = c_norm_sqr(step);
    if (length2 > max_step2) {
        step = clip_step(step, length2);
    }
    let next = (*c).s + step;
    let done = finite && length2 <= tol2 * max(c_norm_sqr(next), 1.0);
    if (finite) {
        (*c).s = next;
    }
    (*c).running = !done && finite;
    return done;
}

// Plain Newton on slots first..count (mirrors newton::newton_batch). Returns (converged mask,
// iterations). Each slot gets exactly the iterations the Rust gives it (at most
// NEWTON_MAX_ITER); only the schedule differs. The Rust steps all slots in lockstep. Here
// the slots go in pairs, both chains of a pair evaluated in one straight block (a software
// renderer runs one chain latency-bound otherwise), a lane idling once its pair is done. The
// pair is read from the slot array once and written back once: an iterate kept at a per-lane
// slot index (a chain moving on to its next slot by itself) is a gather and a scatter at
// every step on a software renderer, dearer than the idling (README, "Tuning notes").
fn newton_batch(sys: Sys, seeds: ptr<function, Slots>, first: u32, count: u32) -> vec2<u32> {
    var converged = 0u;
    var iterations = 0u;
    for (var k = first; k < count; k += 2u) {
        let has_b = k + 1u < count;
        var a = Chain((*seeds)[k], true);
        var b = Chain((*seeds)[min(k + 1u, SLOTS - 1u)], has_b);
        for (var it = 0u; it < NEWTON_MAX_ITER && (a.running || b.running); it++) {
            let va = characteristic_unguarded(sys, a.s);
            let vb = characteristic_unguarded(sys, b.s);
            if (a.running) {
                iterations += 1u;
                if (chain_step(&a, va, degenerate(sys, a.s))) {
                    converged |= 1u << k;
                }
            }
            if (b.running) {
                iterations += 1u;
                if (chain_step(&b, vb, degenerate(sys, b.s))) {
                    converged |= 1u << (k + 1u);
                }
            }
        }
        (*seeds)[k] = a.s;
        if (has_b) {
            (*seeds)[k + 1u] = b.s;
        }
    }
    return vec2<u32>(converged, iterations);
}

// Mirrors point::zero_multiplicity.
fn zero_multiplicity(sys: Sys) -> real {
    if (is_beam(sys)) {
        return ZERO_MULT_BEAM;
    }
    return select(ZERO_MULT_TAUT, ZERO_MULT_SAG, is_sag(sys));
}

// Mirrors Device::lower_own_root (TMD).
fn lower_own_root(sys: Sys) -> cx {
    if (sys.eta < 1.0) {
        return cx(-sys.eta * sys.nu, -sys.nu * sqrt(1.0 - sys.eta * sys.eta));
    }
    return cx(-sys.nu * (sys.eta + sqrt(sys.eta * sys.eta - 1.0)), 0.0);
}

// Mirrors point::damper_seed.
fn damper_seed(sys: Sys) -> cx {
    if (!is_tmd()) {
        return cx(0.0, 1.0);
    }
    if (sys.eta < 1.0) {
        return cx(-sys.eta * sys.nu, sys.nu * sqrt(1.0 - sys.eta * sys.eta));
    }
    return cx(-sys.nu / (sys.eta + sqrt(sys.eta * sys.eta - 1.0)), 0.0);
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
    var jw = cx(0.0, omega);
    let t = system_terms(sys, jw);
    let kappa = c_div(t.tn, t.dtd);
    if (has_dashpot(sys)) {
        jw = jw - c_div(t.td, t.dtd);
    }
    let a1 = 2.0 * sys.eta * sys.nu;
    let a0 = sys.nu * sys.nu;
    let mu_pi = sys.mu * PI;
    let k2 = kappa * (mu_pi * a1);
    let k1 = kappa * (mu_pi * a0);
    let c2 = k2 + cx(a1, 0.0) - jw;
    let c1 = k1 + cx(a0, 0.0) - jw * a1;
    let c0 = -(jw * a0);
    var a = lower_own_root(sys);
    for (var i = 0u; i < PAIR_NEWTON_ITER; i++) {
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

// Mirrors Device::far_field_polynomial (TMD): (a, b, c) of N − 2D = aS² + bS + c.
fn far_field_polynomial(sys: Sys) -> vec3<real> {
    let mu_pi = sys.mu * PI;
    return vec3<real>(
        2.0 * mu_pi * sys.eta * sys.nu - 2.0,
        mu_pi * sys.nu * sys.nu - 4.0 * sys.eta * sys.nu,
        -(2.0 * sys.nu * sys.nu),
    );
}

// Mirrors Device::far_field_roots (TMD; the upper root only).
fn far_field_upper_root(sys: Sys) -> cx {
    let p = far_field_polynomial(sys);
    let a = p.x;
    let b = p.y;
    let c = p.z;
    if (abs(a) < FAR_FIELD_LINEAR_BELOW) {
        return cx(-c / b, 0.0);
    }
    let disc = b * b - 4.0 * a * c;
    let centre = -b / (2.0 * a);
    if (disc < 0.0) {
        return cx(centre, sqrt(-disc) / abs(2.0 * a));
    }
    return cx(centre + sqrt(disc) / (2.0 * a), 0.0);
}

// Mirrors point::far_field_seed.
fn far_field_seed(sys: Sys) -> MaybeCx {
    var out: MaybeCx;
    out.ok = false;
    out.s = cx(0.0, 0.0);
    if (!is_tmd()) {
        return out;
    }
    let upper = far_field_upper_root(sys);
    out.s = upper;
    out.ok = c_is_finite(upper) && upper.x < FAR_FIELD_LEFT_OF;
    return out;
}

// Mirrors point::damper_is_light.
fn damper_is_light(sys: Sys) -> bool {
    return is_tmd() && sys.eta <= LIGHT_DAMPING;
}

// Mirrors point::taut_first_order_seeds (slots 1..count).
fn taut_first_order_seeds(sys: Sys, seeds: ptr<function, Slots>, count: u32) {
    let sc = r_sincos(PI * sys.position);
    var prev = real(0.0);
    var cur = sc.x;
    var coef = real(0.0);
    var near = real(0.0);
    if (has_dashpot(sys)) {
        coef = sys.dash_coef;
        near = min(sys.dash_position, 1.0 - sys.dash_position);
    }
    for (var k = 1u; k < count; k++) {
        let n = real(k);
        let jn = cx(0.0, n);
        let z = device_impedance(sys, jn);
        let x = c_fast_div(z.n, z.d);
        var correction = x * (cur * cur / PI);
        if (has_dashpot(sys)) {
            let kappa = 2.0 * PI * PI * n * near * coef;
            correction -= c_fast_div(cx(0.0, n * near * kappa), cx(kappa, -1.0));
        }
        if (c_is_finite(correction)) {
            (*seeds)[k] = jn - correction;
        }
        let next = 2.0 * sc.y * cur - prev;
        prev = cur;
        cur = next;
    }
}

// Mirrors point::beam_first_order_seeds (slots 1..count).
fn beam_first_order_seeds(sys: Sys, bare_base: u32, seeds: ptr<function, Slots>, count: u32) {
    let a = min(sys.position, 1.0 - sys.position);
    var theta = PI * a;
    var layer = real(0.0);
    var two_m = real(1.0);
    if (is_clamped(sys)) {
        let delta = 1.0 / sys.bending;
        let span = 1.0 - 2.0 * delta;
        theta = PI * (a - delta) / span;
        layer = r_exp(-(sys.bending * a)) * PI / (sys.bending * span);
        two_m = span;
    }
    let sc = r_sincos(theta);
    var prev = real(0.0);
    var cur = sc.x;
    for (var k = 1u; k < count; k++) {
        let jw = cx(0.0, bare_freq(bare_base, k - 1u));
        let z = device_impedance(sys, jw);
        let x = c_fast_div(z.n, z.d);
        let phi = cur + layer * real(k);
        let correction = x * (phi * phi / (PI * two_m));
        if (c_is_finite(correction)) {
            (*seeds)[k] = jw - correction;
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
            return cx(p.x, REAL_SEED_NUDGE * max(c_abs(p), REAL_SEED_MIN_MODULUS));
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
fn accept_root(s: cx, found: ptr<function, Slots>, n_found: u32, zero_floor: real) -> bool {
    if (!plausible_root(s, zero_floor)) {
        return false;
    }
    for (var i = 0u; i < n_found; i++) {
        if (same_root((*found)[i], s)) {
            return false;
        }
    }
    return true;
}

// Mirrors point::min_root_norm2.
fn min_root_norm2(sys: Sys) -> real {
    if (!is_tmd() || sys.eta < 1.0) {
        return MIN_ROOT_NORM2;
    }
    let near = MIN_ROOT_FRACTION * sys.nu / (sys.eta + sqrt(sys.eta * sys.eta - 1.0));
    return min(MIN_ROOT_NORM2, near * near);
}

// Mirrors point::plausible_root.
fn plausible_root(s: cx, zero_floor: real) -> bool {
    return c_is_finite(s) && c_norm_sqr(s) > zero_floor;
}

// Mirrors point::same_root (with the point solver's tolerance).
fn same_root(known: cx, s: cx) -> bool {
    let t = NEWTON_TOL * DUPLICATE_TOLS;
    return c_norm_sqr(known - s) <= t * t * max(c_norm_sqr(s), 1.0);
}

// Mirrors point::solve_point_from.
// `defer`: instead of the slow, divergent parts (a deflated retry, the heavy-TMD search),
// return STATUS_DEFER; the deferred pass solves those points in full (the GPU's schedule;
// the per-point mathematics is the Rust one).
// Results go to `out` (not returned by value: the struct holds an array).
fn solve_point_from(sys: Sys, bare_base: u32, warm: Warm, prev: ptr<function, Slots>, prev2: ptr<function, Slots>, defer: bool, out: ptr<function, PointRoots>) {
    let count = MODES + 2u;
    (*out).valid = 0u;
    (*out).count = count;
    (*out).status = STATUS_OK;
    (*out).iterations = 0u;
    if (defer && needs_heavy(sys)) {
        (*out).status = STATUS_DEFER;
        return;
    }
    let zero = zero_multiplicity(sys);
    let first = select(1u, 0u, is_tmd());

    var iterates: Slots;
    for (var k = first; k < count; k++) {
        iterates[k] = seed_of(sys, bare_base, k, warm, prev, prev2);
    }
    var seeds = iterates;
    if (warm.history == 0u && !is_sag(sys) && !is_beam(sys)) {
        taut_first_order_seeds(sys, &iterates, count);
    }
    if (warm.history == 0u && is_beam(sys)) {
        beam_first_order_seeds(sys, bare_base, &iterates, count);
    }
    if (warm.history == 0u && damper_is_light(sys)) {
        // Mirrors solve_point_from: on a taut cable, not a mode with a node at the device.
        let aim = iterates[0].y;
        let taut = !is_sag(sys) && !is_beam(sys);
        var nearest = 1u;
        var nearest_moves = !taut || abs(r_sincos(PI * sys.position).x) >= PAIR_NODE;
        for (var k = 2u; k < count; k++) {
            let moves = !taut || abs(r_sincos(PI * real(k) * sys.position).x) >= PAIR_NODE;
            if (moves && (!nearest_moves || abs(bare_freq(bare_base, k - 1u) - aim) < abs(bare_freq(bare_base, nearest - 1u) - aim))) {
                nearest = k;
                nearest_moves = true;
            }
        }
        let pair = pair_seeds(sys, bare_freq(bare_base, nearest - 1u));
        if (pair.ok) {
            iterates[0] = pair.lower;
            iterates[nearest] = pair.upper;
        }
    }
    let batch = newton_batch(sys, &iterates, first, count);
    (*out).iterations += batch.y;
    let zero_floor = min_root_norm2(sys);
    if (defer) {
        accept_all_or_defer(&iterates, first, count, batch.x, zero_floor, out);
        return;
    }

    var found: Slots;
    var n_found = 0u;
    for (var k = first; k < count; k++) {
        var s = fold_upper(iterates[k]);
        var ok = (batch.x & (1u << k)) != 0u && accept_root(s, &found, n_found, zero_floor);
        if (!ok) {
            let r = newton_deflated(sys, seeds[k], &found, n_found, zero, NEWTON_MAX_ITER);
            (*out).iterations += r.iterations;
            s = fold_upper(r.s);
            ok = r.converged && accept_root(s, &found, n_found, zero_floor);
            // Mirrors solve_point_from: retries either side of a seed another slot's root took.
            if (!ok && k >= 1u) {
                let spacing = RETRY_OFFSET * seeds[k].y / real(k);
                for (var side = 0u; side < 2u && !ok; side++) {
                    let offset = select(spacing, -spacing, side == 0u);
                    let retry = newton_deflated(sys, cx(seeds[k].x, seeds[k].y + offset), &found, n_found, zero, NEWTON_MAX_ITER);
                    (*out).iterations += retry.iterations;
                    s = fold_upper(retry.s);
                    ok = retry.converged && accept_root(s, &found, n_found, zero_floor);
                }
            }
        }
        if (ok) {
            (*out).roots[k] = s;
            (*out).valid |= 1u << k;
            found[n_found] = s;
            n_found += 1u;
        } else if ((*out).status == STATUS_OK) {
            (*out).status = STATUS_FAILED + k;
        }
    }
    if (is_tmd()) {
        complete_heavy_tmd(sys, &found, &n_found, out);
        // Mirrors solve_point_from: a failed seed made good by the heavy completion.
        if ((*out).status != STATUS_OK && n_found >= count - first) {
            (*out).status = STATUS_OK;
        }
    }
}

// The acceptance loop of solve_point_from where any rejection defers the point (the first
// pass): slot k is accepted when it converged, is finite and not tiny, and is no duplicate
// of an accepted root; with every earlier slot accepted (else the point was deferred), those
// are all slots j < k. So: every pair checked at the loops' indices (fixed counts, which a
// software renderer reads without gathers), no list of found roots. Nothing is left for
// complete_heavy_tmd: points it has work for were deferred before the Newton batch.
fn accept_all_or_defer(iterates: ptr<function, Slots>, first: u32, count: u32, converged: u32, zero_floor: real, out: ptr<function, PointRoots>) {
    for (var k = first; k < count; k++) {
        let s = fold_upper((*iterates)[k]);
        var ok = has_bit(converged, k) && plausible_root(s, zero_floor);
        for (var j = 0u; j < SLOTS; j++) {
            if (j >= first && j < k && same_root(fold_upper((*iterates)[j]), s)) {
                ok = false;
            }
        }
        if (!ok) {
            (*out).status = STATUS_DEFER;
            return;
        }
        (*out).roots[k] = s;
        (*out).valid |= 1u << k;
    }
}

// Mirrors point::solve_point (with `defer` as in solve_point_from).
fn solve_point(sys: Sys, bare_base: u32, warm: Warm, prev: ptr<function, Slots>, prev2: ptr<function, Slots>, defer: bool, out: ptr<function, PointRoots>) {
    solve_point_from(sys, bare_base, warm, prev, prev2, defer, out);
    if (warm.history > 0u && (*out).status != STATUS_OK) {
        if (defer) {
            (*out).status = STATUS_DEFER;
            return;
        }
        let spent = (*out).iterations;
        solve_point_from(sys, bare_base, Warm(0u, 0u, 0u), prev, prev2, false, out);
        (*out).iterations += spent;
    }
}

fn beta_abs(sys: Sys, z: cx) -> real {
    return amplitude_ratio_abs(sys, z);
}

// Mirrors point::needs_heavy.
fn needs_heavy(sys: Sys) -> bool {
    if (!is_tmd()) {
        return false;
    }
    let own = damper_seed(sys);
    let far = far_field_seed(sys);
    let apart = far.ok && c_norm_sqr(far.s - own) > FAR_FIELD_APART * FAR_FIELD_APART;
    return apart || sys.eta >= HEAVY_DAMPING;
}

// Mirrors point::complete_heavy_tmd.
fn complete_heavy_tmd(sys: Sys, found: ptr<function, Slots>, n_found: ptr<function, u32>, out: ptr<function, PointRoots>) {
    let own = damper_seed(sys);
    var far = far_field_seed(sys);
    far.ok = far.ok && c_norm_sqr(far.s - own) > FAR_FIELD_APART * FAR_FIELD_APART;
    let heavy = sys.eta >= HEAVY_DAMPING;
    if (!far.ok && !heavy) {
        return;
    }
    var top = real(0.0);
    for (var i = 0u; i < *n_found; i++) {
        top = max(top, (*found)[i].y);
    }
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
            if (c_norm_sqr((*found)[i] - seed) < CANDIDATE_KNOWN_DIST2) {
                near = true;
            }
        }
        if ((*out).count >= SLOTS || near) {
            continue;
        }
        let r = newton_deflated(sys, seed, found, *n_found, zero_multiplicity(sys), CANDIDATE_MAX_ITER);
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
        if (r.converged && accept_root(s, found, *n_found, min_root_norm2(sys)) && keep) {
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

// Mirrors point::scan_real_axis: the signs first, then the brackets where the sign changes,
// in order (a software renderer runs a loop's body at least once even where no lane needs
// it: bracketing inside the sampling loop cost a wasted search per sample).
fn scan_real_axis(sys: Sys, found: ptr<function, Slots>, n_found: ptr<function, u32>, out: ptr<function, PointRoots>) {
    let samples = SCAN_SAMPLES;
    let lo = max(sys.nu * SCAN_LO, SCAN_LO_MIN);
    let hi = sys.nu * SCAN_HI * (1.0 + sys.eta);
    var positive = 0u;
    for (var i = 0u; i < samples; i++) {
        if (characteristic(sys, cx(-scan_abscissa(lo, hi, i, samples), 0.0)).f.x > 0.0) {
            positive |= 1u << i;
        }
    }
    // Bit i − 1: the sign changes between samples i − 1 and i.
    var changes = (positive ^ (positive >> 1u)) & ((1u << (samples - 1u)) - 1u);
    while (changes != 0u) {
        let i = firstTrailingBit(changes) + 1u;
        changes &= changes - 1u;
        if ((*out).count >= SLOTS) {
            continue;
        }
        var a = scan_abscissa(lo, hi, i - 1u, samples);
        var b = scan_abscissa(lo, hi, i, samples);
        var a_positive = has_bit(positive, i - 1u);
        var t = (a + b) * 0.5;
        for (var it = 0u; it < SCAN_MAX_ITER; it++) {
            let v = characteristic(sys, cx(-t, 0.0));
            (*out).iterations += 1u;
            let ft = v.f.x;
            if ((ft > 0.0) == a_positive) {
                a = t;
                a_positive = ft > 0.0;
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
        let tol2 = NEWTON_TOL * NEWTON_TOL * SCAN_DUPLICATE_TOLS2;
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
}

// Sample i of the real-axis scan (the `abscissa` closure of point::scan_real_axis).
fn scan_abscissa(lo: real, hi: real, i: u32, samples: u32) -> real {
    let u = real(i) / real(samples - 1u);
    return lo + (hi - lo) * u * u;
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
    let count = (*roots).count;
    let found = (*roots).valid;
    let real_tol2 = REAL_AXIS_TOL * REAL_AXIS_TOL;
    var reals = 0u;
    for (var k = 0u; k < count; k++) {
        let s = (*roots).roots[k];
        if (has_bit(found, k) && s.y * s.y <= real_tol2 * c_norm_sqr(s)) {
            reals |= 1u << k;
        }
    }
    let none = NO_SLOT;
    var damper = none;
    if (is_tmd()) {
        if ((found & reals) != 0u && !has_dashpot(sys)) {
            damper = firstTrailingBit(found & reals);
        } else {
            var best = real(-1.0);
            for (var k = 0u; k < count; k++) {
                if (!has_bit(found, k)) {
                    continue;
                }
                let b2 = amplitude_ratio_norm_sqr(sys, (*roots).roots[k]);
                if (b2 > best) {
                    best = b2;
                    damper = k;
                }
            }
        }
        if (damper != none) {
            let s = (*roots).roots[damper];
            out.freq[0] = c_abs(s);
            out.zeta[0] = select(-s.x / out.freq[0], real(1.0), has_bit(reals, damper));
            out.valid |= 1u;
        }
    }
    // Cable modes by rank in Im S (ties by slot): see the Rust for why not a sort.
    let damper_bit = select(1u << damper, 0u, damper == none);
    let eligible = found & ~reals & ~damper_bit;
    for (var k = 0u; k < count; k++) {
        if (!has_bit(eligible, k)) {
            continue;
        }
        let s = (*roots).roots[k];
        var rank = 0u;
        for (var j = 0u; j < count; j++) {
            let t = (*roots).roots[j];
            if (j != k && has_bit(eligible, j) && (t.y < s.y || (t.y == s.y && j < k))) {
                rank += 1u;
            }
        }
        if (rank < MODES) {
            out.freq[rank + 1u] = c_abs(s);
            out.zeta[rank + 1u] = -s.x / out.freq[rank + 1u];
            out.valid |= 1u << (rank + 1u);
        }
    }
    if (countOneBits(eligible) < MODES && out.status == STATUS_OK) {
        out.status = STATUS_MISSING;
    }
    return out;
}

// Mirrors point::objective_value; −∞ for a failed point.
fn objective_value(modes: ptr<function, PointModes>) -> f32 {
    let neg_inf = bitcast<f32>(F32_NEG_INF_BITS);
    if ((*modes).status != STATUS_OK) {
        return neg_inf;
    }
    var acc = select(real(0.0), REAL_MAX, OBJECTIVE_MIN);
    for (var k = 0u; k < MODE_VALUES; k++) {
        let w = real(params.weights[k]);
        if (w == 0.0) {
            continue;
        }
        if (!has_bit((*modes).valid, k)) {
            return neg_inf;
        }
        let z = (*modes).zeta[k];
        if (OBJECTIVE_MIN) {
            acc = min(acc, w * z);
        } else {
            acc += w * z;
        }
    }
    return f32(acc);
}
