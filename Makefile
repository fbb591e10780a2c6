# The two commands of the README: `make demo` and `make test`.
# Both do all set-up on a fresh machine: Debian packages (apt-get), a Python
# venv with the pinned requirements, the release build and the packaging.
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
CARGO ?= cargo
FMU := target/fmu/MovingCantileverBeam.fmu

.PHONY: demo test sysdeps venv fmu lint doc msrv-check standalone-check cargo-test pytest bench examples coupled whatif soak perf fuzz-long clean

# The packaging tool builds the linux64 libraries with the venv's cargo-zigbuild and zig
# (requirements.txt); its tests build stand-in libraries of other platforms with the same zig.
export CARGO_ZIGBUILD := $(abspath $(VENV))/bin/cargo-zigbuild
export PACKAGING_ZIG := $(abspath $(VENV))/bin/python-zig

sysdeps:
	@bash .ci/sysdeps.sh

venv: $(VENV)/.stamp
$(VENV)/.stamp: requirements.txt
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --disable-pip-version-check -q -r requirements.txt
	touch $@

# Portable by default (glibc >= 2.17, stripped; debug information in target/fmu/debug/linux64/).
# `cargo run -p packaging --release -- --no-zig` builds with the plain cargo toolchain instead.
fmu: venv
	$(CARGO) run -p packaging --release -q

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings

# API docs of every crate, warnings (broken links, missing docs) are errors.
doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

# rust-version of Cargo.toml against what the workspace uses (.ci/msrv_check.py).
msrv-check:
	python3 .ci/msrv_check.py

# No tracked file points outside the repository (.ci/standalone_check.sh).
standalone-check:
	bash .ci/standalone_check.sh

cargo-test: venv
	$(CARGO) test --workspace --release

pytest: venv fmu
	$(PY) -m pytest -q tests/python

# The FMU is packaged before `cargo test`: the Rust end-to-end tests import it.
test: sysdeps venv lint doc msrv-check fmu cargo-test pytest standalone-check

demo: sysdeps venv fmu
	$(PY) examples/paper_example1.py

bench:
	$(CARGO) bench --workspace

# The beam coupled with the ServoAxis FMU under fmpy's SSP master and examples/coupled.py
# (docs/COUPLING.md), and the Dask what-if sweep (200 runs on a local cluster).
coupled: venv fmu
	$(PY) examples/coupled.py --out out

whatif: venv fmu
	$(PY) examples/whatif.py --out out

# The long memory runs of docs/RELIABILITY.md (a few minutes).
soak:
	$(CARGO) build --release -p moving-beam-fmu --example soak
	$(CARGO) run --release -q -p moving-beam-fmu --example soak -- 10000 1000000 1000
	valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=1 \
		$${CARGO_TARGET_DIR:-target}/release/examples/soak 100 20000 100

# Every example script (figures in out/); docs/RESULTS.md says which figures it embeds.
examples: venv fmu
	for a in "" --fd; do $(PY) examples/paper_example1.py $$a && $(PY) examples/paper_example2.py $$a || exit 1; done
	$(PY) examples/paper_example2.py --fd --modes 301
	$(PY) examples/paper_example2.py --modes 8
	$(PY) examples/paper_example2.py --modes 30
	$(PY) examples/approximate_controllability.py
	$(PY) examples/drive_table.py
	$(PY) examples/eigenfrequencies.py --refine
	$(PY) examples/minimum_time.py

# The side-by-side comparison with the paper-style baselines and the scaling sweep of
# docs/PERFORMANCE.md (about 5 minutes; the stiff-solver baseline runs under a 120 s cap).
perf: venv fmu
	$(PY) -m pytest -q -s tests/perf
	mkdir -p out
	$(PY) tests/perf/side_by_side.py --json out/perf.json
	$(PY) tests/perf/scaling.py

# The long call-sequence fuzz of docs/RELIABILITY.md (about 1e6 FMI 2.0 calls and 1e6 FMI 3.0
# Co-Simulation calls on both FMI 3.0 FMUs, and the FMI 3.0 Model Exchange run until 1e6 calls on
# Model Exchange instances, in parallel; about 6 minutes).
fuzz-long: fmu
	FMU_FUZZ_CALLS=1000000 FMU_FUZZ_ME_CALLS=1000000 FMU_FUZZ_SEED=1 $(CARGO) test -p fmu-e2e --release --test call_fuzz -- --nocapture

clean:
	rm -rf target out $(VENV)
