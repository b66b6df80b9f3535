"""Start-up: the commands that need no plotting, optimising or sweeping load none of those libraries,
and the plain-Python root solver that replaced SciPy's on the design path gives SciPy's roots."""

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import brentq

from strainwave.geometry.brent import brent_root

HEAVY = ("scipy", "matplotlib", "ezdxf", "tomlkit", "dask", "distributed", "pyarrow")

PROBE = """
import sys
from strainwave.cli.main import main
try:
    main({argv!r})
except SystemExit:
    pass
print("LOADED", *sorted({{m.split('.')[0] for m in sys.modules}} & set({heavy!r})))
"""


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["design", "--help"], ["sweep", "--help"], ["design"]])
def test_light_commands_load_no_heavy_module(argv):
    out = subprocess.run([sys.executable, "-c", PROBE.format(argv=argv, heavy=HEAVY)],
                         capture_output=True, text=True, check=True).stdout
    loaded = out.strip().splitlines()[-1].split()[1:]
    assert loaded == []


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["design", "--help"], ["export", "--help"],
                                  ["sweep", "--help"]])
def test_version_and_help_load_no_numpy(argv):
    """Parsers are declared without the method's code: NumPy alone takes about 0.25 s to import."""
    out = subprocess.run([sys.executable, "-c", PROBE.format(argv=argv, heavy=("numpy",))],
                         capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1].split()[1:] == []


def test_sweep_help_states_the_batch_default():
    from strainwave.design.sweep import DEFAULT_BATCH_SIZE
    from strainwave.cli.main import build_parser
    sweep = build_parser()._subparsers._group_actions[0].choices["sweep"]
    assert f"(default {DEFAULT_BATCH_SIZE})" in " ".join(sweep.format_help().split())


def test_plot_help_states_the_animation_default():
    from strainwave.outputs.animation import DEFAULT_FRAMES
    from strainwave.cli.main import build_parser
    plot = build_parser()._subparsers._group_actions[0].choices["plot"]
    assert f"{DEFAULT_FRAMES} frames" in " ".join(plot.format_help().split())


CASES = [
    (lambda x: x ** 3 - 2 * x - 5, 2.0, 3.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 1e-3, -10.0, 1.0),
    (lambda x: (x - 0.3) ** 3, 0.0, 1.0),                            # flat root: many bisections
    (lambda x: math.atan(1e6 * (x - 1e-7)), -1.0, 1.0),             # steep root
    (lambda x: x, -1.0, 0.5),
]


@pytest.mark.parametrize("f, a, b", CASES)
@pytest.mark.parametrize("xtol, rtol", [(2e-12, 4 * np.finfo(float).eps), (1e-16, 1e-15), (1e-6, 1e-10)])
def test_brent_root_gives_scipys_root(f, a, b, xtol, rtol):
    try:
        expected = brentq(f, a, b, xtol=xtol, rtol=rtol)
    except RuntimeError:                    # SciPy does not converge either: neither may return
        with pytest.raises(ValueError, match="did not converge"):
            brent_root(f, a, b, xtol, rtol)
        return
    assert brent_root(f, a, b, xtol, rtol) == expected


def test_brent_root_refuses_a_bracket_without_sign_change_and_unconverged_runs():
    with pytest.raises(ValueError, match="different signs"):
        brent_root(lambda x: x * x + 1, -1.0, 1.0)
    with pytest.raises(ValueError, match="did not converge"):
        brent_root(lambda x: (x - 0.3) ** 3, 0.0, 1.0, maxiter=3)
