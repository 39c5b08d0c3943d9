"""ONERA dynamic-stall fits and stall flutter, from Python.

A thin layer over the stallfit Rust crate, which does all the work. Tables come back as dicts
of numpy arrays, one per column, so ``pandas.DataFrame(result)`` works; errors are
:class:`StallfitError` with the command line's message.

>>> import stallfit
>>> h = stallfit.model(alpha0_deg=9.8, alphav_deg=9.9, k=0.104)   # Table 7, case 1
>>> round(float(h["cl"][0]), 3)
0.632
"""

from ._stallfit import (  # noqa: F401
    Fit,
    StallfitError,
    __version__,
    flutter_boundary,
    flutter_linear,
    harmonics,
    harmonics_of_files,
    lco_branch,
    model,
    read_loop,
    simulate,
    statics,
)

__all__ = [
    "Fit",
    "StallfitError",
    "__version__",
    "flutter_boundary",
    "flutter_linear",
    "harmonics",
    "harmonics_of_files",
    "lco_branch",
    "model",
    "read_loop",
    "simulate",
    "statics",
]
