#!/usr/bin/env bash
# The planning cost of a minimal move (criterion, `cargo bench -p planner --bench mintime`,
# the reused-optimizer benches of the paper's beam) side by side with a reference commit,
# alternated REF / this checkout for ROUNDS rounds (default 2) so that both see the same load.
#
#   bash tests/perf/mintime_compare.sh [REF]          # about 2 minutes per round on 2 cores
#   FILTER=minimal_command bash tests/perf/mintime_compare.sh REF   # a run-time command's search
#   THIS_BENCH=1 ...   # run this checkout's benches/mintime.rs in REF too (REF must have its API)
#
# REF's sources are built from `git archive` in WORK (default a new temporary directory; its
# target/release is seeded from this checkout's CARGO_TARGET_DIR when it has none). Prints the
# criterion estimate (the middle of its `time:` interval) of each bench per round and side.
set -euo pipefail
ref=${1:-main}
rounds=${ROUNDS:-2}
filter=${FILTER:-reused_optimizer}
root=$(git rev-parse --show-toplevel)
cd "$root"
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}
work=${WORK:-$(mktemp -d)}
mkdir -p "$work/src"
echo "reference: $ref = $(git rev-parse --short "$ref"), this checkout: $(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo ' + changes')"
git archive "$ref" | tar -x -C "$work/src"
if [ -n "${THIS_BENCH:-}" ]; then
    cp fmu-src/planner/benches/mintime.rs "$work/src/fmu-src/planner/benches/mintime.rs"
fi
if [ ! -d "$work/target/release" ] && [ -d "$CARGO_TARGET_DIR/release" ]; then
    mkdir -p "$work/target"
    cp -r --reflink=auto "$CARGO_TARGET_DIR/release" "$work/target/"
fi
bench() { # $1 label, $2 source root, $3 target dir
    (cd "$2" && CARGO_TARGET_DIR=$3 cargo bench -q -p planner --bench mintime -- "$filter" 2>&1) |
        awk -v side="$1" '/^minimal_(move|command)/ {name = $1}
            /time:/ {for (i = 1; i <= NF; i++) if ($i == "time:") print side ": " name " estimate " $(i + 3) " " $(i + 4)}'
}
for round in $(seq "$rounds"); do
    echo "round $round (load $(cut -d' ' -f1 /proc/loadavg))"
    bench "$ref" "$work/src" "$work/target"
    bench "this" "$root" "$CARGO_TARGET_DIR"
done
