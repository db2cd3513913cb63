// The sweep kernel: each invocation solves POINTS_PER_THREAD consecutive points (warm-starting
// along the fastest axis), keeps its own top-k list, and folds the per-axis maxima and the
// failure counts into atomics. Mirrors optimizer/sweep/cpu.rs (run_points) and
// optimizer/sweep/job.rs (hash32, digits, system).

@group(0) @binding(BINDING_PARAMS) var<storage, read> params: Params;
@group(0) @binding(BINDING_AXIS_VALUES) var<storage, read> axis_values: array<real>;
@group(0) @binding(BINDING_BARE) var<storage, read> bare: array<real>;
@group(0) @binding(BINDING_TOP) var<storage, read_write> top: array<TopEntry>;
@group(0) @binding(BINDING_AXIS_MAX) var<storage, read_write> axis_max: array<atomic<u32>>;
@group(0) @binding(BINDING_COUNTERS) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(BINDING_FIELD) var<storage, read_write> field: array<real>;
// Points the first pass defers to the second, by index; region [field_base, +chunk_count),
// their number in counters[DEFER_BASE + segment].
@group(0) @binding(BINDING_DEFERRED) var<storage, read_write> deferred: array<u32>;

// Set per pipeline: the field variant also writes every point's values.
override WRITE_FIELD: bool = false;
// SAMPLING_GRID or seeded random points.
override SAMPLING: u32 = 0u;
// The objective is a minimum over modes (else a weighted sum).
override OBJECTIVE_MIN: bool = true;

// Mirrors job::hash32.
fn hash32(x: u32) -> u32 {
    let state = x * PCG_MULTIPLIER + PCG_INCREMENT;
    let word = ((state >> ((state >> PCG_SELECT_SHIFT) + PCG_BASE_SHIFT)) ^ state) * PCG_OUTPUT_MULTIPLIER;
    return (word >> PCG_OUTPUT_SHIFT) ^ word;
}

// Mirrors job::scale_to.
fn scale_to(hash: u32, n: u32) -> u32 {
    return ((hash >> SCALE_BITS) * n) >> SCALE_BITS;
}

// Mirrors SweepJob::digits: slot table indices of a flat point index.
fn digits_of(index: u32) -> array<u32, AXES> {
    var d: array<u32, AXES>;
    if (SAMPLING == SAMPLING_GRID) {
        var rest = index;
        for (var k = i32(AXES) - 1; k >= 0; k--) {
            let n = params.counts[k];
            d[k] = rest % n;
            rest = rest / n;
        }
    } else {
        for (var k = 0u; k < AXES; k++) {
            let salt = hash32(params.seed + k);
            d[k] = scale_to(hash32(index ^ salt), params.counts[k]);
        }
    }
    return d;
}

// The digits of index + 1 given those of index (grid sampling; no integer division).
fn next_digits(d: array<u32, AXES>) -> array<u32, AXES> {
    var e = d;
    for (var k = i32(AXES) - 1; k >= 0; k--) {
        e[k] += 1u;
        if (e[k] < params.counts[k]) {
            break;
        }
        e[k] = 0u;
    }
    return e;
}

fn slot_value(slot: u32, d: u32) -> real {
    return axis_values[params.offsets[slot] + d];
}

// Mirrors SweepJob::system.
fn system_at(d: array<u32, AXES>) -> Sys {
    var sys: Sys;
    let lambda2 = slot_value(SLOT_LAMBDA2, d[SLOT_LAMBDA2]);
    let base = d[SLOT_LAMBDA2] * BARE_STRIDE;
    sys.sag = lambda2 != 0.0;
    sys.c1 = bare[base + BARE_C1];
    sys.c2 = bare[base + BARE_C2];
    sys.bending = bare[base + BARE_BENDING];
    sys.beam = sys.bending != 0.0;
    sys.clamped = bare[base + BARE_CLAMPED] != 0.0;
    sys.position = slot_value(SLOT_POSITION, d[SLOT_POSITION]);
    sys.mu = slot_value(SLOT_MASS_RATIO, d[SLOT_MASS_RATIO]);
    sys.nu = slot_value(SLOT_FREQ_RATIO, d[SLOT_FREQ_RATIO]);
    sys.eta = slot_value(SLOT_DAMPING, d[SLOT_DAMPING]);
    sys.xi = slot_value(SLOT_DAMPING, d[SLOT_DAMPING]);
    sys.dashpot = bare[base + BARE_DASHPOT] != 0.0;
    sys.dash_position = bare[base + BARE_DASHPOT + 1u];
    sys.dash_coef = bare[base + BARE_DASHPOT + 2u];
    sys.support = bare[base + BARE_SUPPORT];
    return sys;
}

// An f32 as a u32 that orders like the float (for atomicMax); 0 means "no value".
fn ordered_bits(x: f32) -> u32 {
    let b = bitcast<u32>(x);
    if ((b & F32_SIGN_BIT) != 0u) {
        return ~b;
    }
    return b | F32_SIGN_BIT;
}

// Mirrors reduce::better: higher objective first, lower index on ties.
fn better(o1: f32, i1: u32, o2: f32, i2: u32) -> bool {
    return o1 > o2 || (o1 == o2 && i1 < i2);
}

fn write_field(local: u32, objective: f32, modes: ptr<function, PointModes>) {
    let base = (params.field_base + local) * FIELD_STRIDE;
    field[base + FIELD_OBJECTIVE] = real(objective);
    field[base + FIELD_STATUS] = real((*modes).status);
    field[base + FIELD_VALID] = real((*modes).valid);
    for (var k = 0u; k < MODE_VALUES; k++) {
        field[base + FIELD_MODES + 2u * k] = (*modes).zeta[k];
        field[base + FIELD_MODES + 2u * k + 1u] = (*modes).freq[k];
    }
}

// A thread's reductions: its top-k list, best first, padded with empty entries (−∞,
// NO_INDEX), and its cached per-slot maxima.
struct Local {
    top_obj: array<f32, TOP_K>,
    top_idx: array<u32, TOP_K>,
    cache_idx: array<u32, AXES>,
    cache_bits: array<u32, AXES>,
}

fn local_new() -> Local {
    var l: Local;
    let neg_inf = bitcast<f32>(F32_NEG_INF_BITS);
    for (var k = 0u; k < TOP_K; k++) {
        l.top_obj[k] = neg_inf;
        l.top_idx[k] = NO_INDEX;
    }
    for (var k = 0u; k < AXES; k++) {
        l.cache_idx[k] = NO_INDEX;
        l.cache_bits[k] = 0u;
    }
    return l;
}

// Raises one axis maximum to `bits`. The atomicMax only where the value goes up (most points
// do not raise it): on a CPU it is a locked compare-exchange loop per lane, the load a move.
// The value only grows, so a stale load can only cause a needless atomicMax.
fn raise_axis_max(i: u32, bits: u32) {
    if (atomicLoad(&axis_max[i]) < bits) {
        atomicMax(&axis_max[i], bits);
    }
}

// Mirrors Reduction::record.
fn record(l: ptr<function, Local>, index: u32, d: array<u32, AXES>, objective: f32, status: u32) {
    if (status != STATUS_OK) {
        atomicAdd(&counters[COUNTER_FAILED], 1u);
        atomicAdd(&counters[COUNTER_BY_STATUS + status - STATUS_FAILED], 1u);
        return;
    }
    // Any point beats an empty entry (its index is below NO_INDEX), so this is "the list is
    // not full, or the point beats its last entry". The point then bubbles down the list:
    // every lane touches the same entry at each step (a shift to a per-lane position would
    // be a gather and a scatter per step on a software renderer).
    if (better(objective, index, (*l).top_obj[TOP_K - 1u], (*l).top_idx[TOP_K - 1u])) {
        var o = objective;
        var i = index;
        for (var k = 0u; k < TOP_K; k++) {
            let ko = (*l).top_obj[k];
            let ki = (*l).top_idx[k];
            let wins = better(o, i, ko, ki);
            (*l).top_obj[k] = select(ko, o, wins);
            (*l).top_idx[k] = select(ki, i, wins);
            o = select(o, ko, wins);
            i = select(i, ki, wins);
        }
    }
    let bits = ordered_bits(objective);
    for (var k = 0u; k < AXES; k++) {
        if (d[k] != (*l).cache_idx[k]) {
            if ((*l).cache_idx[k] != NO_INDEX) {
                raise_axis_max(params.offsets[k] + (*l).cache_idx[k], (*l).cache_bits[k]);
            }
            (*l).cache_idx[k] = d[k];
            (*l).cache_bits[k] = bits;
        } else {
            (*l).cache_bits[k] = max((*l).cache_bits[k], bits);
        }
    }
}

// Flushes the cached maxima and writes the top-k list of list number `list`.
fn finish(l: ptr<function, Local>, list: u32) {
    for (var k = 0u; k < AXES; k++) {
        if ((*l).cache_idx[k] != NO_INDEX) {
            raise_axis_max(params.offsets[k] + (*l).cache_idx[k], (*l).cache_bits[k]);
        }
    }
    for (var k = 0u; k < TOP_K; k++) {
        top[list * TOP_K + k] = TopEntry((*l).top_obj[k], (*l).top_idx[k]);
    }
}

// Whether the driver has cut this invocation's loops short. llvmpipe (lavapipe) ends every
// loop of an invocation after its first pass once the invocation has run 65 535 loop
// iterations in all (LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop), silently; the limit
// never resets, so a loop of params.probe (= 2) iterations run at the end stops short exactly
// when something before it may have been cut. The host then reruns the chunk with fewer
// points per invocation (optimizer/sweep/gpu/backend.rs, Schedule).
fn loops_cut_short() -> bool {
    var n = 0u;
    for (var i = 0u; i < params.probe; i++) {
        n += 1u;
    }
    return n < params.probe;
}

// Reads back top-k list number `list` (a later deferred window adds to an earlier one's).
fn local_load(list: u32) -> Local {
    var l = local_new();
    for (var k = 0u; k < TOP_K; k++) {
        let e = top[list * TOP_K + k];
        l.top_obj[k] = e.objective;
        l.top_idx[k] = e.index;
    }
    return l;
}

// Which run of points invocation `thread` takes: consecutive invocations are spread over the
// whole range, so that a driver that hands each worker a contiguous block of workgroups still
// gets a mix of cheap and costly points. The invocations fill a table of SPREAD columns row
// by row; runs are numbered column by column (a bijection on 0..threads, ragged last row).
fn run_of(thread: u32, threads: u32) -> u32 {
    let full_rows = threads / SPREAD;
    let extra = threads - full_rows * SPREAD; // columns with one more row
    let column = thread % SPREAD;
    let row = thread / SPREAD;
    return column * full_rows + min(column, extra) + row;
}

// First pass: consecutive points with warm starts; the slow cases are deferred.
@compute @workgroup_size(WORKGROUP_SIZE)
fn sweep_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let thread = gid.x + gid.y * params.threads_per_row;
    if (thread >= params.threads) {
        return;
    }
    let first = run_of(thread, params.threads) * params.points_per_thread;
    let last = min(first + params.points_per_thread, params.chunk_count);
    var l = local_new();
    var prev: Slots;
    var prev2: Slots;
    var warm = Warm(0u, 0u, 0u);
    var d = digits_of(params.chunk_start + first);
    for (var local = first; local < last; local++) {
        let index = params.chunk_start + local;
        if (local > first) {
            if (SAMPLING == SAMPLING_GRID) {
                d = next_digits(d);
            } else {
                d = digits_of(index);
            }
        }
        let sys = system_at(d);
        let follows = SAMPLING == SAMPLING_GRID && d[AXES - 1u] > 0u && local > first;
        if (!follows) {
            warm.history = 0u;
        }
        var roots: PointRoots;
        solve_point(sys, d[0] * BARE_STRIDE, warm, &prev, &prev2, true, &roots);
        if (roots.status == STATUS_DEFER) {
            let slot = atomicAdd(&counters[DEFER_BASE + params.segment], 1u);
            deferred[params.field_base + slot] = index;
            warm.history = 0u;
            continue;
        }
        var modes = label_point(sys, &roots);
        let objective = objective_value(&modes);
        record(&l, index, d, objective, modes.status);
        if (WRITE_FIELD) {
            write_field(local, objective, &modes);
        }
        if (SAMPLING == SAMPLING_GRID) {
            // Random points never warm-start: no copies of the roots for them.
            prev2 = prev;
            prev = roots.roots;
            warm.prev2_valid = warm.prev_valid;
            warm.prev_valid = roots.valid;
            warm.history = select(0u, warm.history + 1u, roots.status == STATUS_OK);
        }
    }
    finish(&l, params.top_base + thread);
    if (loops_cut_short()) {
        atomicAdd(&counters[CUT_BASE], 1u);
    }
}

// Second pass: the deferred points, solved in full from cold seeds, in windows of
// threads × deferred_per_thread queue entries, one dispatch per window (so that each
// invocation's work stays bounded however many points were deferred). Its lists follow the
// first pass's (top_base + threads + thread); windows after the first add to them.
@compute @workgroup_size(WORKGROUP_SIZE)
fn sweep_deferred(@builtin(global_invocation_id) gid: vec3<u32>) {
    let thread = gid.x + gid.y * params.threads_per_row;
    if (thread >= params.threads) {
        return;
    }
    let n = atomicLoad(&counters[DEFER_BASE + params.segment]);
    let per = params.deferred_per_thread;
    let window_end = min(n, params.deferred_start + params.threads * per);
    let first = params.deferred_start + run_of(thread, params.threads) * per;
    let last = min(first + per, window_end);
    let list = params.top_base + params.threads + thread;
    let later = params.deferred_start > 0u;
    if (later && first >= last) {
        return;
    }
    var l = local_new();
    if (later) {
        l = local_load(list);
    }
    var prev: Slots;
    var prev2: Slots;
    for (var q = first; q < last; q++) {
        let index = deferred[params.field_base + q];
        let d = digits_of(index);
        let sys = system_at(d);
        var roots: PointRoots;
        solve_point(sys, d[0] * BARE_STRIDE, Warm(0u, 0u, 0u), &prev, &prev2, false, &roots);
        var modes = label_point(sys, &roots);
        let objective = objective_value(&modes);
        record(&l, index, d, objective, modes.status);
        if (WRITE_FIELD) {
            write_field(index - params.chunk_start, objective, &modes);
        }
    }
    finish(&l, list);
    if (loops_cut_short()) {
        atomicAdd(&counters[CUT_BASE + 1u], 1u);
    }
}
