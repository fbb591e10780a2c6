"""Reference run of the FMU by fmpy for the Rust importer test (tests/rust/fmi_importer.rs).

usage: python fmpy_reference.py FMU OUT.csv

Runs the default experiment (start and stop time from modelDescription.xml) with fmpy's
co-simulation master at 1 ms communication steps, default parameters, and writes one row per
communication point: time, tip.position, tip.velocity, base.force, beam.vibrationEnergy,
every float with 17 significant digits (round-trips a double exactly).
"""

import sys

from fmpy import simulate_fmu

COLUMNS = ["tip.position", "tip.velocity", "base.force", "beam.vibrationEnergy"]
STEP = 1e-3


def main(fmu, out):
    result = simulate_fmu(fmu, output_interval=STEP, output=COLUMNS)
    with open(out, "w") as f:
        f.write(",".join(["time"] + COLUMNS) + "\n")
        for row in result:
            f.write(",".join("%.17g" % row[name] for name in ["time"] + COLUMNS) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
