"""The S-tooth example as built, for the tests: a cup (face width 10 mm, 40 mm from the diaphragm to
the teeth's rear face) with a 10 um CS root clearance, a 50 N m load and a cam error of ``cam_um``."""

from pathlib import Path

from strainwave.design.files import load_design

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-s-tooth.toml"

AS_BUILT = """
[modification]
root_clearance = 0.010

[errors]
cam_amplitude = {cam_mm}

[load]
torque_nm = 50.0
engaged_clearance = 0.002

[material]
youngs_modulus = 206000.0
"""


def s_tooth_as_built(directory: Path, cam_um: float):
    """The design, written to ``directory`` (a design file is read from a path) and loaded."""
    text = EXAMPLE.read_text().replace("working_depth = 0.576",
                                       "working_depth = 0.576\nface_width = 10.0\ncup_length = 40.0")
    path = Path(directory) / "s-tooth-as-built.toml"
    path.write_text(text + AS_BUILT.format(cam_mm=cam_um * 1e-3))
    return load_design(path)
