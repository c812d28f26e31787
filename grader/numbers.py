"""Numbers printed beside the limit they were judged by: never rounded onto the wrong side.

A scene fails when SSIM is below its floor or the gate's fraction above its limit, and the
printed figures must say so: SSIM 0.8997 against a floor of 0.9 is "0.8997 is below 0.900",
never "0.900 is below 0.900", and a 1.004 % fraction against 1 % is "1.004 %", not "1.0 %".
:func:`beside` adds decimals until the printed value and limit compare as the real ones do.
"""

from __future__ import annotations

MAX_EXTRA_DIGITS = 6


def beside(value: float, limit: float, digits: int, scale: float = 1.0) -> tuple[str, str]:
    """(value, limit) formatted with ``digits`` decimals (times ``scale``), more where fewer would
    show them equal or in the wrong order; exactly equal numbers stay at ``digits``."""
    v, lim = value * scale, limit * scale
    for d in range(digits, digits + MAX_EXTRA_DIGITS + 1):
        sv, sl = f"{v:.{d}f}", f"{lim:.{d}f}"
        if (float(sv) > float(sl)) == (v > lim) and (float(sv) < float(sl)) == (v < lim):
            return sv, sl
    return sv, sl


def shown(value: float, limit: float | None, digits: int, scale: float = 1.0) -> str:
    """The value alone, as :func:`beside` prints it next to ``limit`` (None: plain ``digits``)."""
    if limit is None:
        return f"{value * scale:.{digits}f}"
    return beside(value, limit, digits, scale)[0]
