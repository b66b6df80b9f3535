"""jsonable writes +-infinity as null, as it writes NaN: strict JSON has no word for either.

Before, NaN became null but an infinity stayed a float, which ``json.dumps`` writes as ``Infinity``:
not JSON (a strict parser, and the shipped schema's "number", refuse it).
"""

import dataclasses
import json
import math

import numpy as np

from strainwave.design.results import evaluation_dict, jsonable


def test_infinities_become_null_like_nan():
    value = {"a": math.inf, "b": [-math.inf, np.float64(np.inf), 1.5], "c": np.array([1.0, -np.inf, np.nan]),
             "d": (np.float32(np.inf), 0.0), "e": math.nan}
    assert jsonable(value) == {"a": None, "b": [None, None, 1.5], "c": [1.0, None, None], "d": [None, 0.0], "e": None}
    json.dumps(jsonable(value), allow_nan=False)        # strict JSON: raises on NaN / Infinity left in


def test_finite_values_are_kept_exactly():
    # The largest finite double and the smallest subnormal are numbers, not infinities.
    for v in (1.7976931348623157e308, -5e-324, 0.0, -0.0):
        assert jsonable(v) == v and math.copysign(1.0, jsonable(v)) == math.copysign(1.0, v)
    assert jsonable(np.float64(2.5)) == 2.5 and type(jsonable(np.float64(2.5))) is float


def test_an_infinite_figure_is_written_as_null(example):
    ev = dataclasses.replace(example, figures={**example.figures, "meshing_start_deg": math.inf})
    text = json.dumps(evaluation_dict(ev), allow_nan=False)
    assert json.loads(text)["figures"]["meshing_start_deg"] is None
