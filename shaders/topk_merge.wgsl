// Merges groups of MERGE_GROUP top-k lists into one, repeatedly, so that only a handful of
// lists is read back. Mirrors reduce::TopK::merge.

@group(0) @binding(BINDING_MERGE_IN) var<storage, read> merge_in: array<TopEntry>;
@group(0) @binding(BINDING_MERGE_OUT) var<storage, read_write> merge_out: array<TopEntry>;
@group(0) @binding(BINDING_MERGE_PARAMS) var<storage, read> merge: MergeParams;

fn merge_better(o1: f32, i1: u32, o2: f32, i2: u32) -> bool {
    return o1 > o2 || (o1 == o2 && i1 < i2);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn topk_merge(@builtin(global_invocation_id) gid: vec3<u32>) {
    let out_list = gid.x + gid.y * merge.threads_per_row;
    let n_out = (merge.lists + MERGE_GROUP - 1u) / MERGE_GROUP;
    if (out_list >= n_out) {
        return;
    }
    var obj: array<f32, TOP_K>;
    var idx: array<u32, TOP_K>;
    var n = 0u;
    let first_list = out_list * MERGE_GROUP;
    let last_list = min(first_list + MERGE_GROUP, merge.lists);
    for (var l = first_list; l < last_list; l++) {
        for (var k = 0u; k < TOP_K; k++) {
            let e = merge_in[l * TOP_K + k];
            if (e.index == NO_INDEX) {
                break; // lists are sorted: the rest is empty too
            }
            if (n == TOP_K && !merge_better(e.objective, e.index, obj[TOP_K - 1u], idx[TOP_K - 1u])) {
                break; // and every later entry of this list is worse still
            }
            var j = min(n, TOP_K - 1u);
            while (j > 0u && merge_better(e.objective, e.index, obj[j - 1u], idx[j - 1u])) {
                obj[j] = obj[j - 1u];
                idx[j] = idx[j - 1u];
                j -= 1u;
            }
            obj[j] = e.objective;
            idx[j] = e.index;
            n = min(n + 1u, TOP_K);
        }
    }
    let neg_inf = bitcast<f32>(F32_NEG_INF_BITS);
    for (var k = 0u; k < TOP_K; k++) {
        var e: TopEntry;
        e.objective = select(neg_inf, obj[k], k < n);
        e.index = select(NO_INDEX, idx[k], k < n);
        merge_out[out_list * TOP_K + k] = e;
    }
}
