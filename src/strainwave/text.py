"""Numbers written for people: the summaries, the report and the figures share these.

No imports beyond the standard library, so that every layer (command line, outputs) may use them.
"""

from __future__ import annotations


def fixed(value: float, digits: int, plus: bool = False) -> str:
    """``value`` with ``digits`` decimals, and no minus sign on a value that rounds to zero (``plus``:
    a plus sign on the others, and on zero).

    A numerically zero figure (a contact solved to 1e-12 mm, a dead band of picometres) would
    otherwise print as "-0.000", which reads as a small negative value that matters.
    """
    text = f"{value:.{digits}f}"
    if text.startswith("-") and float(text) == 0.0:
        text = text[1:]
    return "+" + text if plus and not text.startswith(("-", "n")) else text
