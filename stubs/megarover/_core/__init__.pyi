"""
megarover native core: vehicle model (sim) and robot logic (firmware/core)
"""

from megarover._core import (
    estimation as estimation,
    sensing as sensing,
    sim as sim
)
