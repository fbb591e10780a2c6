"""The FMU's variable table in markdown, read from the modelDescription.xml of the built FMU.

    python examples/variable_table.py [path/to/MovingCantileverBeam.fmu]

Columns: name, causality, variability, type, start, unit, description, one row per model
variable in the order of modelDescription.xml. The README holds this output between the markers
<!-- variable-table:begin --> and <!-- variable-table:end -->;
tests/python/test_examples.py checks that it is up to date.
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


def table(fmu):
    """The markdown table (a string ending in a newline) of the FMU at path `fmu`."""
    md = read_model_description(str(fmu))
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    for v in md.modelVariables:
        start = f"`{cell(v.start)}`" if v.start not in (None, "") else ""
        row = (f"`{v.name}`", v.causality, v.variability, v.type, start, cell(unit_of(v)), cell(v.description))
        lines.append("| " + " | ".join(cell(c) if i not in (0, 4) else c for i, c in enumerate(row)) + " |")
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
