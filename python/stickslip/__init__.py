"""stickslip: stability and bifurcation analysis of friction oscillators, from Python. The default
model is the paper's: a mass on a moving belt with LuGre friction and the Stribeck effect.

The computations run in the compiled C++ core (stickslip._core) with the GIL released; results are
objects whose arrays are read-only numpy views into the C++ results. See docs/python.md.

    >>> import stickslip as ss
    >>> p = ss.Parameters(vb=1.75e-3)
    >>> ss.hopf_points(p, "sigma2", 0, 200).values      # the paper's S2: sigma2 = 86.76...
    >>> ss.analyze(p.replace(sigma2=50)).stable         # S3: False
    >>> ss.simulate(p.replace(sigma2=50), t_end=50).attractor   # 'cycle' (stick-slip)
    >>> chain = ss.Model("belt_chain", blocks=3)        # ss.models() lists every model
    >>> ss.hopf_points(p, model=chain).values           # the same values on three blocks

Bad input raises stickslip.InputError, a ValueError, with the command line's message, naming
this function's arguments where the CLI names its options (rtol=1 for --rtol 1).
"""

from ._core import (  # noqa: F401  (the public API)
    __version__,
    Analysis,
    Boundary,
    Chart,
    Condition,
    CycleBranch,
    CycleCurve,
    CycleMeasures,
    EigenTrack,
    HopfCurve,
    HopfPoint,
    HopfScan,
    NeutralInterval,
    InputError,
    Model,
    Parameters,
    Simulation,
    Sweep,
    analyze,
    basin,
    chart,
    cycle_curve,
    cycles,
    eigenvalues,
    hopf_curve,
    hopf_points,
    label_name,
    map,
    models,
    parameter_table,
    region_map,
    request_fields,
    simulate,
    sweep,
)

__all__ = [
    "Analysis", "Boundary", "Chart", "Condition", "CycleBranch", "CycleCurve", "CycleMeasures", "EigenTrack",
    "HopfCurve", "HopfPoint", "HopfScan", "InputError", "Model", "NeutralInterval", "Parameters",
    "Simulation", "Sweep",
    "analyze", "basin", "chart", "cycle_curve", "cycles", "eigenvalues", "hopf_curve", "hopf_points", "label_name",
    "map", "models", "parameter_table", "region_map", "request_fields", "simulate", "sweep",
]

# Tracebacks and reprs say stickslip.InputError, not stickslip._core.InputError.
for _name in __all__:
    try:
        globals()[_name].__module__ = __name__
    except (AttributeError, TypeError):  # functions of extension modules keep theirs
        pass
del _name


def __getattr__(name):
    # stickslip.plot (matplotlib) is imported on first use, so that `import stickslip` stays fast
    # and works without matplotlib.
    if name == "plot":
        import importlib

        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'stickslip' has no attribute {name!r}")
