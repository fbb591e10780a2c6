"""The FMU's variable table in markdown, read from the modelDescription.xml of the built FMU.

    python examples/variable_table.py [path/to/MovingCantileverBeam.fmu]
    python examples/variable_table.py target/fmu/fmi3/MovingCantileverBeam.fmu

Columns: name, causality, variability, type, start, unit, description, one row per model
variable in the order of modelDescription.xml. The README holds this output between the markers
<!-- variable-table:begin --> and <!-- variable-table:end -->;
tests/python/test_examples.py checks that it is up to date.

For an FMI 3.0 FMU (fmiVersion 3.0) the table has two more columns after type: the value
reference (FMI 3.0 arrays have one reference for all their elements) and the array size
(`[11]` for an array of 11, empty for a scalar); the types are FMI 3.0's (Float64, Int32,
Boolean, String) and the independent variable `time` is a row. docs/interface.md holds it
between <!-- variable-table-fmi3:begin --> and <!-- variable-table-fmi3:end -->
(tests/python/test_docs.py checks it).
"""

import pathlib
import sys

from fmpy import read_model_description

HEADER = ("name", "causality", "variability", "type", "start", "unit", "description")


def cell(value):
    """A markdown table cell: empty for None, pipes escaped, code style for names and starts."""
    if value is None or value == "":
        return ""
    return str(value).replace("|", "\\|")


def unit_of(v):
    if v.unit:
        return v.unit
    declared = getattr(v, "declaredType", None)
    return getattr(declared, "unit", None) if declared is not None else None


HEADER3 = ("name", "causality", "variability", "type", "value reference", "array size", "start", "unit",
           "description")


def size_of(v):
    """`[n]` (or `[n, m]`) for an FMI 3.0 array with fixed dimensions, empty for a scalar."""
    if not v.dimensions:
        return ""
    return "[" + ", ".join(str(d.start if d.start is not None else f"vr {d.valueReference}")
                           for d in v.dimensions) + "]"


def table(fmu):
    """The markdown table (a string ending in a newline) of the FMU at path `fmu`."""
    md = read_model_description(str(fmu))
    fmi3 = md.fmiVersion.startswith("3")
    header = HEADER3 if fmi3 else HEADER
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for v in md.modelVariables:
        start = f"`{cell(v.start)}`" if v.start not in (None, "") else ""
        extra = (str(v.valueReference), size_of(v)) if fmi3 else ()
        row = (f"`{v.name}`", v.causality, v.variability, v.type, *extra, start, cell(unit_of(v)),
               cell(v.description))
        code = (0, 4 + len(extra))
        lines.append("| " + " | ".join(cell(c) if i not in code else c for i, c in enumerate(row)) + " |")
    return "\n".join(lines) + "\n"


def main(argv):
    if argv:
        fmu = pathlib.Path(argv[0])
    else:
        import beamfmu

        fmu = beamfmu.fmu_path()
    if not fmu.exists():
        sys.exit(f"{fmu} not found: build it with `make fmu` (or pass its path)")
    sys.stdout.write(table(fmu))


if __name__ == "__main__":
    main(sys.argv[1:])
