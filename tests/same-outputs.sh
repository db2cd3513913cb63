#!/usr/bin/env bash
# Checks that a change leaves every output document unchanged: builds BASE (a git revision,
# default HEAD) in a scratch worktree and the working tree as it is, runs both binaries on
# every shipped case (run --out, spec, run --json) and on sweep/frf/modes/cable examples, and
# compares the outputs byte for byte. Only wall-clock fields ("seconds", "points_per_s") are
# masked; the recorded command lines are the same because both runs use the same arguments.
#
#     tests/same-outputs.sh [BASE] [--ignore REGEX]...
#
# --ignore drops lines matching REGEX from every file before comparing (for a change that
# adds a field on purpose, e.g. --ignore '"format": 1'). Exit 0 when all outputs agree.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
base=HEAD
ignores=()
while [ $# -gt 0 ]; do
    case "$1" in
        --ignore) ignores+=("$2"); shift 2 ;;
        *) base="$1"; shift ;;
    esac
done
scratch=${SAME_OUTPUTS_DIR:-${TMPDIR:-/tmp}/cabledamp-same-outputs}
mkdir -p "$scratch"
rev=$(git rev-parse --verify "$base^{commit}")
worktree="$scratch/base-$rev"
if [ ! -d "$worktree" ]; then
    git worktree add --detach "$worktree" "$rev" >/dev/null
fi
echo "building base $rev" >&2
(cd "$worktree" && CARGO_TARGET_DIR="$scratch/target-base" cargo build --release --quiet --bin cabledamp)
echo "building the working tree" >&2
cargo build --release --quiet --bin cabledamp
export NODEVICE_SELECT=1

outputs() { # BINARY DIR
    local bin=$1 dir=$2
    rm -rf "$dir"
    mkdir -p "$dir"
    cp -r "$repo/cases" "$dir/cases"
    (
        cd "$dir"
        set +e
        for case in cases/*.toml; do
            name=$(basename "$case" .toml)
            "$bin" run "$case" --out "out-$name" --backend cpu --quiet >"run-$name.txt" 2>&1
            echo "exit $?" >>"run-$name.txt"
            "$bin" run "$case" --json --backend cpu --quiet >"run-$name.json" 2>/dev/null
            if [ -f "out-$name/result.json" ]; then
                "$bin" spec "out-$name/result.json" --out "spec-$name" >"spec-$name.txt" 2>&1
                echo "exit $?" >>"spec-$name.txt"
            fi
        done
        "$bin" run --backend cpu --quiet >run-default.txt 2>&1
        "$bin" sweep --backend cpu --quiet --position 0.1:0.5:5 --mass-ratio 0.01:0.05:3 \
            --freq-ratio 0.9:1.1:5 --damping-ratio log:0.02:0.5:6 --lambda2 0:2:2 --modes 4 \
            --target-modes 0,1 --field sweep-tmd.csv --json >sweep-tmd.json 2>&1
        "$bin" sweep --backend cpu --quiet --device viscous --position 0.02:0.1:3 \
            --viscous-coef log:0.1:30:20 --modes 3 --target-modes 1,2 --objective weighted \
            --weights 2,1 --field sweep-viscous.csv >sweep-viscous.txt 2>&1
        "$bin" frf --mass-ratio 0.02 --damping-ratio 0.1 --curve frf.csv --svg frf.svg --json >frf.json 2>&1
        "$bin" frf --device viscous --viscous-coef 0.5 --position 0.05 --lambda2 1 >frf-viscous.txt 2>&1
        "$bin" modes --json >modes.json 2>&1
        "$bin" modes --lambda2 2 --device viscous --viscous-coef 1 --position 0.1 --modes 4 >modes-viscous.txt 2>&1
        "$bin" cable --length-m 93 --mass-per-m 114.09 --tension-n 5.017e6 \
            --axial-stiffness-n 3.2e9 --diameter-m 0.225 --json >cable.json 2>&1
    )
    # Mask wall-clock figures, then whatever the caller chose to ignore.
    find "$dir" -type f ! -path "$dir/cases/*" -print0 | xargs -0 sed -i -E \
        -e 's/("(seconds|points_per_s)": )[-0-9.e+]+/\1T/' \
        -e 's/ in [0-9.]+ s([;,. ]|$)/ in T s\1/g' \
        -e 's/refine: [0-9.]+ s in all/refine: T s in all/' \
        -e 's/[0-9.]+e[+-]?[0-9]+ points\/s/T points\/s/' \
        -e 's/: [0-9.]+ s, /: T s, /'
    for pattern in "${ignores[@]+"${ignores[@]}"}"; do
        find "$dir" -type f ! -path "$dir/cases/*" -print0 | xargs -0 sed -i -E "/$pattern/d"
    done
}

echo "running base" >&2
outputs "$scratch/target-base/release/cabledamp" "$scratch/out-base"
echo "running working tree" >&2
outputs "$repo/target/release/cabledamp" "$scratch/out-work"
if diff -r "$scratch/out-base" "$scratch/out-work"; then
    files=$(find "$scratch/out-work" -type f ! -path "*/cases/*" | wc -l)
    echo "same outputs: $files files identical to $rev" >&2
else
    echo "outputs differ from $rev (diff above)" >&2
    exit 1
fi
