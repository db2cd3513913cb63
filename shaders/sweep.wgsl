// The sweep kernel: each invocation solves POINTS_PER_THREAD consecutive points (warm-starting
// along the fastest axis), keeps its own top-k list, and folds the per-axis maxima and the
// failure counts into atomics. Mirrors optimizer/sweep/cpu.rs (run_points) and
// optimizer/sweep/job.rs (hash32, digits, system).

@group(0) @binding(0) var<storage, read> params: Params;
@group(0) @binding(1) var<storage, read> axis_values: array<real>;
@group(0) @binding(2) var<storage, read> bare: array<real>;
@group(0) @binding(3) var<storage, read_write> top: array<TopEntry>;
@group(0) @binding(4) var<storage, read_write> axis_max: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(6) var<storage, read_write> field: array<real>;

// Set per pipeline: the field variant also writes every point's values.
override WRITE_FIELD: bool = false;

// Mirrors job::hash32.
fn hash32(x: u32) -> u32 {
    let state = x * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Mirrors SweepJob::digits: slot table indices of a flat point index.
fn digits_of(index: u32) -> array<u32, AXES> {
    var d: array<u32, AXES>;
    if (params.sampling == SAMPLING_GRID) {
        var rest = index;
        for (var k = i32(AXES) - 1; k >= 0; k--) {
            let n = params.counts[k];
            d[k] = rest % n;
            rest = rest / n;
        }
    } else {
        for (var k = 0u; k < AXES; k++) {
            let salt = hash32(params.seed + k);
            d[k] = hash32(index ^ salt) % params.counts[k];
        }
    }
    return d;
}

fn slot_value(slot: u32, d: u32) -> real {
    return axis_values[params.offsets[slot] + d];
}

// Mirrors SweepJob::system.
fn system_at(d: array<u32, AXES>) -> Sys {
    var sys: Sys;
    let lambda2 = slot_value(0u, d[0]);
    let base = d[0] * BARE_STRIDE;
    sys.sag = lambda2 != 0.0;
    sys.c1 = bare[base + MODES + 1u];
    sys.c2 = bare[base + MODES + 2u];
    sys.position = slot_value(1u, d[1]);
    sys.tmd = params.device == DEVICE_TMD;
    sys.mu = slot_value(2u, d[2]);
    sys.nu = slot_value(3u, d[3]);
    sys.eta = slot_value(4u, d[4]);
    sys.xi = slot_value(4u, d[4]);
    return sys;
}

// An f32 as a u32 that orders like the float (for atomicMax); 0 means "no value".
fn ordered_bits(x: f32) -> u32 {
    let b = bitcast<u32>(x);
    if ((b & 0x80000000u) != 0u) {
        return ~b;
    }
    return b | 0x80000000u;
}

// Mirrors reduce::better: higher objective first, lower index on ties.
fn better(o1: f32, i1: u32, o2: f32, i2: u32) -> bool {
    return o1 > o2 || (o1 == o2 && i1 < i2);
}

fn write_field(local: u32, objective: f32, modes: ptr<function, PointModes>) {
    let base = local * FIELD_STRIDE;
    field[base] = real(objective);
    field[base + 1u] = real((*modes).status);
    field[base + 2u] = real((*modes).valid);
    for (var k = 0u; k < MODE_VALUES; k++) {
        field[base + 3u + 2u * k] = (*modes).zeta[k];
        field[base + 4u + 2u * k] = (*modes).freq[k];
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn sweep_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let thread = gid.x + gid.y * params.threads_per_row;
    if (thread >= params.threads) {
        return;
    }
    let first = thread * params.points_per_thread;
    let last = min(first + params.points_per_thread, params.chunk_count);

    var top_obj: array<f32, TOP_K>;
    var top_idx: array<u32, TOP_K>;
    var n_top = 0u;
    // Per-slot running maxima of the slowly varying slots, flushed when their index changes.
    var cache_idx: array<u32, AXES>;
    var cache_bits: array<u32, AXES>;
    for (var k = 0u; k < AXES; k++) {
        cache_idx[k] = 0xffffffffu;
        cache_bits[k] = 0u;
    }

    var prev: Slots;
    var prev2: Slots;
    var warm = Warm(0u, 0u, 0u);
    for (var local = first; local < last; local++) {
        let index = params.chunk_start + local;
        let d = digits_of(index);
        let sys = system_at(d);
        let follows = params.sampling == SAMPLING_GRID && d[AXES - 1u] > 0u && local > first;
        if (!follows) {
            warm.history = 0u;
        }
        var roots = solve_point(sys, d[0] * BARE_STRIDE, warm, &prev, &prev2);
        var modes = label_point(sys, &roots);
        let objective = objective_value(&modes);
        if (modes.status != STATUS_OK) {
            atomicAdd(&counters[0], 1u);
            atomicAdd(&counters[1u + modes.status - STATUS_FAILED], 1u);
        } else {
            if (n_top < TOP_K || better(objective, index, top_obj[TOP_K - 1u], top_idx[TOP_K - 1u])) {
                var j = min(n_top, TOP_K - 1u);
                while (j > 0u && better(objective, index, top_obj[j - 1u], top_idx[j - 1u])) {
                    top_obj[j] = top_obj[j - 1u];
                    top_idx[j] = top_idx[j - 1u];
                    j -= 1u;
                }
                top_obj[j] = objective;
                top_idx[j] = index;
                n_top = min(n_top + 1u, TOP_K);
            }
            let bits = ordered_bits(objective);
            for (var k = 0u; k < AXES; k++) {
                if (d[k] != cache_idx[k]) {
                    if (cache_idx[k] != 0xffffffffu) {
                        atomicMax(&axis_max[params.offsets[k] + cache_idx[k]], cache_bits[k]);
                    }
                    cache_idx[k] = d[k];
                    cache_bits[k] = bits;
                } else {
                    cache_bits[k] = max(cache_bits[k], bits);
                }
            }
        }
        if (WRITE_FIELD) {
            write_field(local, objective, &modes);
        }
        prev2 = prev;
        prev = roots.roots;
        warm.prev2_valid = warm.prev_valid;
        warm.prev_valid = roots.valid;
        warm.history = select(0u, warm.history + 1u, roots.status == STATUS_OK);
    }
    for (var k = 0u; k < AXES; k++) {
        if (cache_idx[k] != 0xffffffffu) {
            atomicMax(&axis_max[params.offsets[k] + cache_idx[k]], cache_bits[k]);
        }
    }
    let neg_inf = bitcast<f32>(0xff800000u);
    for (var k = 0u; k < TOP_K; k++) {
        var e: TopEntry;
        e.objective = select(neg_inf, top_obj[k], k < n_top);
        e.index = select(NO_INDEX, top_idx[k], k < n_top);
        top[thread * TOP_K + k] = e;
    }
}
