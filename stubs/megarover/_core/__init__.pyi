"""
megarover native core: vehicle model (sim) and robot logic (firmware/core)
"""

from megarover._core import (
    app as app,
    control as control,
    estimation as estimation,
    guidance as guidance,
    link as link,
    log as log,
    sensing as sensing,
    sim as sim,
    sitl as sitl
)
