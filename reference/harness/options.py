"""Comparison policies of the golden harness. The policies belong to the fixture format
(every default and the validation of a fixture's ``[compare]`` table are defined once, in
:mod:`impl.scene.compare_table`, and checked when the fixture is loaded); this module re-exports them
for the harness and adds what only the report needs.
"""
from __future__ import annotations

from impl.scene.compare_table import (DEFAULT_GATES, DEFAULT_PARAMS, PASSES, CompareOptionsError, Gate, Param,
                                Policy, active_passes, available_passes, resolve, validate)

__all__ = ["DEFAULT_GATES", "DEFAULT_PARAMS", "NEAR_THRESHOLD_HEADROOM", "PASSES", "CompareOptionsError",
           "Gate", "Param", "Policy", "active_passes", "available_passes", "resolve", "validate"]

#: A passing comparison whose worst gate keeps less than this fraction of its headroom
#: (distance from the threshold to a perfect match) is flagged "near threshold" in the report.
NEAR_THRESHOLD_HEADROOM = 0.2
