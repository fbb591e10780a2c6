#!/usr/bin/env bash
# The FMU's hot path side by side with a reference commit (default: main), through the C ABI.
#
#   bash tests/perf/hotpath_compare.sh [REF]          # about 10 minutes on 2 cores
#
# 1. Builds REF's sources (git archive into a temporary directory) with this checkout's three
#    measurement files copied in (they call only the exported C functions, so they build on any
#    commit): the bench fmu-src/moving-beam/fmu/benches/do_step.rs and the examples
#    dump_outputs.rs and hotpath.rs.
# 2. Outputs: dump_outputs of both builds (every Real, Integer and Boolean output and the output
#    derivatives at every communication point of its runs, as bits) compared byte for byte; the
#    script stops at the first difference.
# 3. Figures: RUNS (default 5) rounds of the hotpath example, REF then this checkout, then
#    CRITERION_RUNS (default 2) rounds of the criterion bench, REF then this checkout; prints the
#    medians over the rounds and the ratios REF / this.
#
# Environment: CARGO_TARGET_DIR (this checkout's target, default target), WORK (where REF is
# built, default a new temporary directory; its target/release is seeded from this checkout's
# when it has none, which saves rebuilding the dependencies).
set -euo pipefail
ref=${1:-main}
runs=${RUNS:-5}
criterion_runs=${CRITERION_RUNS:-2}
root=$(git rev-parse --show-toplevel)
cd "$root"
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}
work=${WORK:-$(mktemp -d)}
mkdir -p "$work/src"
echo "reference: $ref = $(git rev-parse --short "$ref"), this checkout: $(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo ' + changes')"
git archive "$ref" | tar -x -C "$work/src"
for f in fmu-src/moving-beam/fmu/benches/do_step.rs fmu-src/moving-beam/fmu/examples/dump_outputs.rs \
    fmu-src/moving-beam/fmu/examples/hotpath.rs; do
    mkdir -p "$work/src/$(dirname "$f")"
    cp "$f" "$work/src/$f"
done
if [ ! -d "$work/target/release" ] && [ -d "$CARGO_TARGET_DIR/release" ]; then
    mkdir -p "$work/target"
    cp -r --reflink=auto "$CARGO_TARGET_DIR/release" "$work/target/"
fi
build() { # $1 source root, $2 target dir
    (cd "$1" && CARGO_TARGET_DIR=$2 cargo build --release -q -p moving-beam-fmu \
        --example dump_outputs --example hotpath &&
        CARGO_TARGET_DIR=$2 cargo bench -q -p moving-beam-fmu --bench do_step --no-run 2>/dev/null)
}
build "$work/src" "$work/target"
build "$root" "$CARGO_TARGET_DIR"

"$work/target/release/examples/dump_outputs" >"$work/outputs.ref"
"$CARGO_TARGET_DIR/release/examples/dump_outputs" >"$work/outputs.this"
if ! cmp -s "$work/outputs.ref" "$work/outputs.this"; then
    echo "outputs differ from $ref:"
    cmp "$work/outputs.ref" "$work/outputs.this" || true
    diff "$work/outputs.ref" "$work/outputs.this" | head -4 | cut -c1-200
    exit 1
fi
echo "outputs: bitwise identical to $ref ($(grep -vc '^#' "$work/outputs.this") communication points, $(grep -c '^# ' "$work/outputs.this") runs)"

: >"$work/hotpath.json"
for i in $(seq "$runs"); do
    echo "{\"build\": \"ref\", \"r\": $("$work/target/release/examples/hotpath" 3)}" >>"$work/hotpath.json"
    echo "{\"build\": \"this\", \"r\": $("$CARGO_TARGET_DIR/release/examples/hotpath" 3)}" >>"$work/hotpath.json"
done
: >"$work/criterion.txt"
for i in $(seq "$criterion_runs"); do
    for side in ref this; do
        if [ $side = ref ]; then dir=$work/src target=$work/target; else dir=$root target=$CARGO_TARGET_DIR; fi
        (cd "$dir" && CARGO_TARGET_DIR=$target cargo bench -q -p moving-beam-fmu --bench do_step -- \
            --warm-up-time 1 --measurement-time 3 --noplot 2>/dev/null) |
            grep -E '^(fmi|inst)|time:' | sed "s/^/$side\t/" >>"$work/criterion.txt"
    done
done

python3 - "$work/hotpath.json" "$work/criterion.txt" <<'PY'
import json, re, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
keys = [("do_step_move_ns", "fmi2DoStep, 1 ms, during the move"),
        ("do_step_rest_ns", "fmi2DoStep, 1 ms, at rest"),
        ("get_real_10_ns", "fmi2GetReal of the 10 plotted outputs, after a step of the move"),
        ("get_real_8_ns", "fmi2GetReal of the 8 of them without the norms, after a step at rest")]
print("\nhotpath example: median call, ns (median over %d rounds)" % (len(rows) // 2))
print("| call | ref | this | ref / this |\n|---|---|---|---|")
for k, name in keys:
    ref = statistics.median(r["r"][k] for r in rows if r["build"] == "ref")
    this = statistics.median(r["r"][k] for r in rows if r["build"] == "this")
    print(f"| {name} | {ref:.0f} | {this:.0f} | {ref / this:.2f} |")
unit = {"ns": 1e-3, "µs": 1.0, "us": 1.0, "ms": 1e3, "s": 1e6}
times = {}
name = None
for line in open(sys.argv[2]):
    side, text = line.rstrip("\n").split("\t", 1)
    m = re.search(r"time:\s+\[\S+ \S+ (\S+) (\S+) \S+ \S+\]", text)
    if m:
        times.setdefault(name, {}).setdefault(side, []).append(float(m.group(1)) * unit[m.group(2)])
    else:
        name = text.strip()
print("\ncriterion bench do_step: mean estimate, us (median over rounds)")
print("| bench | ref | this | ref / this |\n|---|---|---|---|")
for name, t in times.items():
    if "ref" in t and "this" in t:
        ref, this = statistics.median(t["ref"]), statistics.median(t["this"])
        print(f"| {name} | {ref:.3f} | {this:.3f} | {ref / this:.2f} |")
PY
