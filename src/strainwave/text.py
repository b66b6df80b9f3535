"""Numbers written for people: the summaries, the report and the figures share these.

No imports beyond the standard library, so that every layer (command line, outputs) may use them.
"""

from __future__ import annotations

import math
import re


def fixed(value: float | None, digits: int = 3, width: int = 0, plus: bool = False) -> str:
    """``value`` with ``digits`` decimals, right-aligned in ``width``, and no minus sign on a value that
    rounds to zero (``plus``: a plus sign on the others, and on zero).

    A numerically zero figure (a contact solved to 1e-12 mm, a dead band of picometres) would
    otherwise print as "-0.000", which reads as a small negative value that matters. None or a value
    that is not finite is no number: "n/a" (the callers say what is missing where a figure can be absent).
    """
    if value is None or not math.isfinite(value):
        return f"{'n/a':>{width}s}"
    text = f"{value:.{digits}f}"
    if text.startswith("-") and float(text) == 0.0:
        text = text[1:]
    if plus and not text.startswith("-"):
        text = "+" + text
    return f"{text:>{width}s}"


def in_modules(text: str) -> str:
    """``text`` with lengths in modules written "0.295 m_n", never a bare "m" (the paper's symbol of
    the module, in the checks' rules) that reads as metres."""
    text = re.sub(r"(?<![\w.])(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?) ?m(?![\w/])", r"\1 m_n", text)
    return re.sub(r"\] m(?![\w/])", "] m_n", text)
