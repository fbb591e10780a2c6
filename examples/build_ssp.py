"""Build Coupled.ssp: examples/ssp/SystemStructure.ssd plus the two packaged FMUs.

    python examples/build_ssp.py [--fmu-dir DIR] [--out FILE]

The FMUs come from `<cargo target dir>/fmu` (`$CARGO_TARGET_DIR`, default `target`), where
`cargo run -p packaging --release` writes them; the archive goes next to them by default
(`<cargo target dir>/fmu/Coupled.ssp`), so no binary is kept in the source tree. Entries are
written in a fixed order with a fixed date, so the archive is byte-identical for identical FMUs.
"""

import argparse
import os
import pathlib
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU_DIR = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
SSD = ROOT / "examples" / "ssp" / "SystemStructure.ssd"
FMUS = ("MovingCantileverBeam.fmu", "ServoAxis.fmu")


def build_ssp(fmu_dir=FMU_DIR, out=None):
    """Write the .ssp and return its path."""
    fmu_dir = pathlib.Path(fmu_dir)
    out = pathlib.Path(out) if out else fmu_dir / "Coupled.ssp"
    entries = [("SystemStructure.ssd", SSD.read_bytes())]
    entries += [(f"resources/{name}", (fmu_dir / name).read_bytes()) for name in FMUS]
    tmp = out.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in entries:
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, data)
    os.replace(tmp, out)
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=FMU_DIR)
    ap.add_argument("--out")
    a = ap.parse_args()
    print(build_ssp(a.fmu_dir, a.out))
