"""megarover: software of the low-cost two-board skid-steer rover.

The vehicle model and the robot logic are C++ (``megarover._core``); this package is the Python
face of them: the public API, the command line and the tools.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("megarover")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

from megarover.plant import (
    FRICTION_MODELS,
    OpenLoopResult,
    Plant,
    PlantParams,
    PlantState,
    make_params,
    param_table,
    simulate_open_loop,
)

__all__ = [
    "FRICTION_MODELS",
    "OpenLoopResult",
    "Plant",
    "PlantParams",
    "PlantState",
    "__version__",
    "make_params",
    "param_table",
    "simulate_open_loop",
]
