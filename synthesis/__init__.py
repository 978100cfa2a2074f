"""Symbolic GR(1) synthesis over BDDs, compatible with Slugs' formats and semantics.

This package never imports ``hri_sim`` or ``mujoco``.
"""

from synthesis.spec import Clause, Spec, SpecError, Variable

__all__ = ["Clause", "Spec", "SpecError", "Variable"]
