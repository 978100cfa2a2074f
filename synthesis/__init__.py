"""Symbolic GR(1) synthesis over BDDs, compatible with Slugs' formats and semantics.

The main names are available from the package itself::

    from synthesis import parse_file, synthesize, Strategy, Unrealizable, AssumptionViolation

Importing the package stays cheap: the exceptions (:mod:`synthesis.errors`) are imported
eagerly; every other name is imported from its module on first use (PEP 562 module
``__getattr__``), so ``import synthesis`` loads neither the parser nor the BDD backend.

This package never imports ``hri_sim`` or ``mujoco``.
"""

from __future__ import annotations

import importlib

from synthesis.errors import (
    AssumptionViolation,
    BackendUnavailable,
    InputError,
    SpecError,
    SpecSyntaxError,
    StrategyFormatError,
    SynthesisError,
    Unrealizable,
)

TYPE_CHECKING = False  # not typing.TYPE_CHECKING: importing typing would cost ~15 ms here
if TYPE_CHECKING:
    from typing import Any

    from synthesis.check import VerifyResult, verify
    from synthesis.counter import counterstrategy
    from synthesis.explicit import ExplicitStrategy
    from synthesis.parser import (
        format_structured,
        parse_file,
        parse_formula,
        parse_slugsin,
        parse_structured,
    )
    from synthesis.spec import Clause, Spec, Variable
    from synthesis.strategy import Strategy, strategy_of, synthesize

_LAZY: dict[str, str] = {
    "Clause": "synthesis.spec",
    "Spec": "synthesis.spec",
    "Variable": "synthesis.spec",
    "parse_file": "synthesis.parser",
    "parse_formula": "synthesis.parser",
    "parse_slugsin": "synthesis.parser",
    "parse_structured": "synthesis.parser",
    "format_structured": "synthesis.parser",
    "Strategy": "synthesis.strategy",
    "synthesize": "synthesis.strategy",
    "strategy_of": "synthesis.strategy",
    "ExplicitStrategy": "synthesis.explicit",
    "verify": "synthesis.check",
    "VerifyResult": "synthesis.check",
    "counterstrategy": "synthesis.counter",
}
"""Public name -> the module that defines it (imported on first access). No name here may be
the name of a submodule (``synthesis.explicit`` is a module, so ``strategy.explicit`` is not
listed)."""

__all__ = [
    "AssumptionViolation",
    "BackendUnavailable",
    "InputError",
    "SpecError",
    "SpecSyntaxError",
    "StrategyFormatError",
    "SynthesisError",
    "Unrealizable",
    "Clause",
    "ExplicitStrategy",
    "Spec",
    "Strategy",
    "Variable",
    "VerifyResult",
    "counterstrategy",
    "format_structured",
    "parse_file",
    "parse_formula",
    "parse_slugsin",
    "parse_structured",
    "strategy_of",
    "synthesize",
    "verify",
]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'synthesis' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
