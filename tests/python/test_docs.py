"""The documentation agrees with the packaged FMU.

* docs/interface.md: its variable table is the one generated from the FMU's modelDescription.xml,
  and every reserved name the FMU already has keeps the reserved causality, variability and type;
  its FMI 3.0 table is the one generated from the FMI 3.0 FMU's, and lists every FMI 2.0
  variable with its value reference or as an element of an array of that many elements.
* documentation/index.html inside the FMU: no heading twice; the natural frequencies it lists for
  the plant are the FMU's own beam.omega1..5 and agree with the exact ones; the figure it shows is
  the plan the FMU runs (ff.position and ff.tipPosition simulated through fmpy, compared point by
  point after mapping the SVG's pixels back to data through its own tick labels).
"""

import html.parser
import pathlib
import re
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))

import variable_table  # noqa: E402

INTERFACE = ROOT / "docs" / "interface.md"


def between(text, name):
    m = re.search(rf"<!-- {name}:begin -->\n(.*?)<!-- {name}:end -->", text, re.S)
    assert m, f"no {name} markers"
    return m.group(1)


def rows(table):
    """The cells of a markdown table's body rows."""
    out = []
    for line in table.splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        out.append([c.strip("`") for c in cells])
    return out


def test_interface_variable_table_is_generated(beam_fmu):
    table = between(INTERFACE.read_text(), "variable-table")
    assert table == variable_table.table(beam_fmu), (
        "docs/interface.md's variable table is stale: paste `python examples/variable_table.py`"
    )


def fmi3_beam_fmu(beam_fmu):
    path = beam_fmu.parent / "fmi3" / beam_fmu.name
    assert path.exists(), f"packaging did not produce {path}"
    return path


def test_interface_fmi3_variable_table_is_generated(beam_fmu, beam_md):
    fmu3 = fmi3_beam_fmu(beam_fmu)
    table = between(INTERFACE.read_text(), "variable-table-fmi3")
    assert table == variable_table.table(fmu3), (
        "docs/interface.md's FMI 3.0 variable table is stale: paste "
        "`python examples/variable_table.py target/fmu/fmi3/MovingCantileverBeam.fmu`"
    )
    # Read back from the page: every FMI 2.0 variable is a row with its value reference, or an
    # element name<i> of an array row whose size counts exactly those elements.
    listed = {r[0]: r for r in rows(table)}
    assert listed["time"][1:6] == ["independent", "continuous", "Float64", "1000000", ""]
    arrays = {n: r for n, r in listed.items() if r[5]}
    elements = {n: 0 for n in arrays}
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
    for v in beam_md.modelVariables:
        if v.name in listed:
            r = listed[v.name]
            assert (r[1], r[3], r[4]) == (v.causality, types[v.type], str(v.valueReference)), v.name
            continue
        base = re.fullmatch(r"(.*?)(\d+)", v.name)
        assert base and base.group(1) in arrays, f"{v.name} is not in the FMI 3.0 table"
        elements[base.group(1)] += 1
    assert set(arrays) == {"shape.w", "shape.v"}
    for name, r in arrays.items():
        assert r[5] == f"[{elements[name]}]" == "[11]", (name, r[5], elements[name])
    assert len(listed) == 1 + len(beam_md.modelVariables) - sum(elements.values()) + len(arrays)


def test_reserved_names_keep_their_contract(beam_md):
    reserved = rows(between(INTERFACE.read_text(), "reserved-names"))
    assert len(reserved) == 23, reserved
    names = [r[0] for r in reserved]
    assert len(set(names)) == len(names)
    have = {v.name: v for v in beam_md.modelVariables}
    for name, causality, variability, vtype, *_ in reserved:
        assert re.fullmatch(r"[a-zA-Z]+\.[a-zA-Z]+", name), name
        v = have.get(name)
        if v is None:
            continue
        assert v.causality == causality, (name, v.causality)
        assert v.type == vtype, (name, v.type)
        if variability != "-":
            assert v.variability == variability, (name, v.variability)


class Page(html.parser.HTMLParser):
    """Headings, table rows and image sources of an HTML page."""

    def __init__(self):
        super().__init__()
        self.headings, self.rows, self.images = [], [], []
        self._heading = None
        self._row = None
        self._cell = None

    def handle_starttag(self, tag, attrs):
        if re.fullmatch(r"h[1-6]", tag):
            self._heading = ""
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = ""
        elif tag == "img":
            self.images.append(dict(attrs)["src"])

    def handle_endtag(self, tag):
        if re.fullmatch(r"h[1-6]", tag) and self._heading is not None:
            self.headings.append(self._heading.strip())
            self._heading = None
        elif tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._heading is not None:
            self._heading += data
        if self._cell is not None:
            self._cell += data


def documentation(fmu):
    with zipfile.ZipFile(fmu) as z:
        files = {n[len("documentation/"):]: z.read(n) for n in z.namelist() if n.startswith("documentation/")}
    page = Page()
    page.feed(files["index.html"].decode())
    return page, files


def test_documentation_headings_are_unique(beam_fmu):
    page, _ = documentation(beam_fmu)
    assert len(page.headings) >= 4, page.headings
    assert len(set(page.headings)) == len(page.headings), page.headings
    for h in ("Model", "Natural frequencies", "Planned move", "Variables"):
        assert h in page.headings, page.headings


def test_documented_frequencies_are_the_fmus(beam_fmu):
    page, _ = documentation(beam_fmu)
    header = next(r for r in page.rows if r and r[0] == "mode")
    assert header[1].startswith("plant omega") and header[3].startswith("exact omega"), header
    table = [r for r in page.rows if r and r[0].isdigit()]
    assert [int(r[0]) for r in table] == [1, 2, 3, 4, 5]
    names = [f"beam.omega{k}" for k in range(1, 6)]
    res = simulate_fmu(str(beam_fmu), stop_time=0.001, output_interval=0.001, output=names)
    for r, name in zip(table, names):
        plant, hz, exact = float(r[1]), float(r[2]), float(r[3])
        fmu = float(res[name][0])
        assert abs(plant - fmu) <= 5e-7 + 1e-9 * fmu, (name, plant, fmu)
        assert abs(hz - fmu / (2 * np.pi)) <= 5e-7 + 1e-9 * fmu, (name, hz, fmu)
        assert abs(exact - fmu) <= 1e-8 * fmu + 5e-7, (name, exact, fmu)


def svg_curves(svg):
    """Each polyline's points mapped back to data units through the tick labels."""
    root = ET.fromstring(svg)
    ns = {"s": "http://www.w3.org/2000/svg"}
    xt, yt = [], []
    for t in root.findall("s:text", ns):
        anchor = t.get("text-anchor")
        if t.text is None or not re.fullmatch(r"-?\d+(\.\d+)?", t.text):
            continue
        if anchor == "end":
            yt.append((float(t.get("y")), float(t.text)))
        elif anchor == "middle":
            xt.append((float(t.get("x")), float(t.text)))
    assert len(xt) >= 3 and len(yt) >= 3, (xt, yt)
    fx = np.polyfit([p for p, _ in xt], [v for _, v in xt], 1)
    fy = np.polyfit([p for p, _ in yt], [v for _, v in yt], 1)
    curves = []
    for line in root.findall("s:polyline", ns):
        pts = np.array([[float(c) for c in p.split(",")] for p in line.get("points").split()])
        curves.append(np.column_stack([np.polyval(fx, pts[:, 0]), np.polyval(fy, pts[:, 1])]))
    return curves, abs(fy[0]) * 0.01


def test_the_figure_shows_the_plan_the_fmu_runs(beam_fmu):
    page, files = documentation(beam_fmu)
    assert page.images == ["planned_move.svg"], page.images
    curves, resolution = svg_curves(files["planned_move.svg"])
    assert len(curves) == 2
    res = simulate_fmu(str(beam_fmu), output_interval=0.01, output=["ff.position", "ff.tipPosition"])
    for curve, name in zip(curves, ["ff.position", "ff.tipPosition"]):
        assert len(curve) == 401
        assert abs(curve[0, 0]) < 1e-9 and abs(curve[-1, 0] - 4.0) < 1e-9
        want = np.interp(curve[:, 0], res["time"], res[name])
        err = np.max(np.abs(curve[:, 1] - want))
        # pixels are printed to 0.01 px: `resolution` m; allow three of them
        assert err < 3 * resolution, (name, err, resolution)
