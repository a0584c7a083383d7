"""aeroplate: supersonic panel flutter of FG-GPL plates with a piezoelectric patch.

The solver is the Rust library ``aeroplate`` (compiled into
``aeroplate._aeroplate``); this package only converts between it and
Python. Every check and every message comes from the core, and heavy calls
release the GIL.

Quick start::

    import numpy as np
    import aeroplate

    m = aeroplate.Model()                          # the paper's Section 4.3 case
    m = m.with_(**{"control.kd": 3e5})             # a changed copy
    m.frequencies().omega_bar                      # natural modes as numpy columns
    m.eigenvalues(mach=3.0)                        # complex numpy array
    r = m.critical_mach()                          # FlutterResult
    s = aeroplate.study(m, {"gpl.weight_fraction": np.linspace(0, 0.01, 11)})
    sw = m.sweep(np.linspace(1.5, 6, 451))         # tracked branches
    fig8 = aeroplate.preset("fig8")                # the paper's cases by name
    fig4 = aeroplate.study_preset("fig4")          # a study preset on its own axes
    aeroplate.reproduce("out", quick=True)         # every table and figure, as the CLI

Keys (``"table.field"``) are those of a TOML case file and of the CLI's
``--set``. Input errors raise :class:`ConfigError` (a ``ValueError``),
numerical failures :class:`SolverError` (a ``RuntimeError``).
"""

from ._aeroplate import (
    Buckling,
    ConfigError,
    Convergence,
    FlutterResult,
    Model,
    NaturalModes,
    Response,
    SolverError,
    StudyResult,
    Sweep,
    __version__,
    design,
    design_study,
    limits,
    lqg_design,
    preset,
    preset_info,
    preset_names,
    response_preset,
    set_limits,
    study,
    study_preset,
)
from ._reproduce import Reproduction, reproduce

__all__ = [
    "Buckling",
    "ConfigError",
    "Convergence",
    "FlutterResult",
    "Model",
    "NaturalModes",
    "Response",
    "SolverError",
    "StudyResult",
    "Sweep",
    "__version__",
    "design",
    "design_study",
    "limits",
    "lqg_design",
    "preset",
    "preset_info",
    "preset_names",
    "reproduce",
    "Reproduction",
    "response_preset",
    "set_limits",
    "study",
    "study_preset",
]
