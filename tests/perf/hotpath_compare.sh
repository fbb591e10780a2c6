#!/usr/bin/env bash
# The FMU's hot path side by side with a reference commit (default: main), through the C ABI.
#
#   bash tests/perf/hotpath_compare.sh [REF]              # about 10 minutes on 2 cores
#   bash tests/perf/hotpath_compare.sh --tolerance [REF]  # outputs compared with their differences
#
# 1. Builds REF's sources (git archive into a temporary directory) with this checkout's three
#    measurement files copied in (they call only the exported C functions, so they build on any
#    commit): the bench fmu-src/moving-beam/fmu/benches/do_step.rs and the examples
#    dump_outputs.rs and hotpath.rs.
# 2. Outputs: dump_outputs of both builds (every Real, Integer and Boolean output and the output
#    derivatives at every communication point of its runs, as bits) compared byte for byte; the
#    script stops at the first difference. With --tolerance (a change that is accurate but not
#    bitwise, e.g. an interpolated evaluation) it reports instead, per run, the largest absolute
#    difference of every Real output (and output derivative) that differs, with the largest
#    magnitude of that output in the run and their ratio; the runs, the communication times and
#    every Integer and Boolean output must still be equal (the script stops otherwise).
# 3. Figures: RUNS (default 5) rounds of the hotpath example, REF then this checkout, then
#    CRITERION_RUNS (default 2) rounds of the criterion bench, REF then this checkout; prints the
#    medians over the rounds and the ratios REF / this.
#
# Environment: CARGO_TARGET_DIR (this checkout's target, default target), WORK (where REF is
# built, default a new temporary directory; its target/release is seeded from this checkout's
# when it has none, which saves rebuilding the dependencies).
set -euo pipefail
mode=bitwise
if [ "${1:-}" = --tolerance ]; then
    mode=tolerance
    shift
fi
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
if [ $mode = tolerance ]; then
    python3 - "$work/outputs.ref" "$work/outputs.this" "$ref" <<'PY'
import struct, sys

def runs(path):
    """Column names and the runs: (header, [(time bits, reals, integers and booleans)])."""
    names, out = {}, []
    for line in open(path):
        line = line.rstrip("\n")
        if line.startswith("## "):
            kind, _, rest = line[3:].partition(" ")
            names[kind] = rest.split()
        elif line.startswith("# restored"):
            continue  # a state restore within the run: its points continue the run
        elif line.startswith("# "):
            out.append((line[2:], []))
        else:
            f = line.split()
            nr = len(names["real"])
            reals = [struct.unpack("<d", struct.pack("<Q", int(x, 16)))[0] for x in f[1:1 + nr]]
            out[-1][1].append((f[0], reals, f[1 + nr:]))
    return names, out

(names, ref), (names2, this) = runs(sys.argv[1]), runs(sys.argv[2])
if names != names2 or [r[0] for r in ref] != [r[0] for r in this]:
    sys.exit("the two builds dump different columns or runs")
real = names["real"]
points = 0
print(f"outputs against {sys.argv[3]}: the largest absolute difference per run of every Real "
      "output that is not bitwise equal (max |ref|: its largest magnitude in the run)")
for (name, a), (_, b) in zip(ref, this):
    if len(a) != len(b):
        sys.exit(f"{name}: {len(a)} against {len(b)} communication points")
    diff = [0.0] * len(real)
    peak = [0.0] * len(real)
    for (ta, ra, ia), (tb, rb, ib) in zip(a, b):
        points += 1
        if ta != tb or ia != ib:
            sys.exit(f"{name}: t bits {ta} / {tb}: time, Integer or Boolean outputs differ")
        for k, (x, y) in enumerate(zip(ra, rb)):
            if struct.pack("<d", x) != struct.pack("<d", y):
                diff[k] = max(diff[k], abs(x - y)) if x == x and y == y else float("inf")
            peak[k] = max(peak[k], abs(x))
    differ = [k for k in range(len(real)) if diff[k] > 0 or diff[k] != diff[k]]
    print(f"\n{name}: {len(differ)} of {len(real)} Real columns differ, the others bitwise equal")
    if differ:
        print("| output | max abs difference | max abs ref | ratio |\n|---|---|---|---|")
        for k in sorted(differ, key=lambda k: -(diff[k] / peak[k] if peak[k] else float("inf"))):
            ratio = diff[k] / peak[k] if peak[k] else float("inf")
            print(f"| {real[k]} | {diff[k]:.3e} | {peak[k]:.3e} | {ratio:.1e} |")
print(f"\n{points} communication points, {len(ref)} runs: times, Integer and Boolean outputs equal")
PY
else
    if ! cmp -s "$work/outputs.ref" "$work/outputs.this"; then
        echo "outputs differ from $ref:"
        cmp "$work/outputs.ref" "$work/outputs.this" || true
        diff "$work/outputs.ref" "$work/outputs.this" | head -4 | cut -c1-200
        exit 1
    fi
    echo "outputs: bitwise identical to $ref ($(grep -vc '^#' "$work/outputs.this") communication points, $(grep -c '^# ' "$work/outputs.this") runs)"
fi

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
