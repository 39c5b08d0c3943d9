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
    wing_parameters,
)



def to_dataframe(table):
    """A result table (a dict of columns, as every function returns) as a ``pandas.DataFrame``.

    Columns of arrays and lists become the frame's columns, in order; a nested dict (the
    ``history`` of :func:`simulate`) is left out, and is a table of its own. Needs pandas
    (``pip install pandas``); without it, ``ImportError`` says so.

    >>> import stallfit
    >>> frame = stallfit.to_dataframe(stallfit.flutter_linear())  # doctest: +SKIP
    >>> list(frame["method"])[:2]  # doctest: +SKIP
    ['pade', 'ug-typical']
    """
    try:
        import pandas
    except ImportError as e:
        raise ImportError("stallfit.to_dataframe needs pandas: pip install pandas") from e
    columns = {k: v for k, v in table.items() if not isinstance(v, dict)}
    return pandas.DataFrame(columns)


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
    "to_dataframe",
    "wing_parameters",
]
