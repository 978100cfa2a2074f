"""The one home for choosing, solving and caching a controller.

A controller (:class:`Controller`) answers the spec's inputs with its outputs (``{"Go": cell}``):
the synthesized GR(1) strategy (:class:`synthesis.strategy.Strategy`), the naive baseline
(:class:`hri_sim.game.naive.NaiveController`), :class:`Recovering` (a controller plus the
recovery and fallback the episode uses after a broken assumption) and a dm_env agent wrapped by
:class:`hri_sim.loop.dm_env_adapter.AgentController` all satisfy it.

The game of a set of parameters is generated once per process (:func:`game_spec`) and solved
once (:func:`solved`); every episode gets its own controller memory (:func:`controller_for`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import Any, Protocol, runtime_checkable

from hri_sim.game.generate import generate
from hri_sim.game.monitors import Monitor, default_response_bound
from hri_sim.game.motion import synthesize_for
from hri_sim.game.naive import NaiveController
from hri_sim.game.params import WorkCellParams
from hri_sim.game.pure import PureController, synthesized_controller
from hri_sim.loop.names import CONTROLLERS
from synthesis.fixpoint import solve
from synthesis.game import compile_spec
from synthesis.spec import Spec
from synthesis.strategy import AssumptionViolation, Strategy, Unrealizable, synthesize

__all__ = [
    "CONTROLLERS",
    "Controller",
    "Recovering",
    "check_controller",
    "controller_for",
    "fallback_move",
    "game_spec",
    "monitor_for",
    "pure_controller",
    "solved",
]



@runtime_checkable
class Controller(Protocol):
    """Answers spec inputs with outputs; keeps its own memory between calls."""

    def initial(self, inputs: Mapping[str, Any]) -> Mapping[str, int | bool]:
        """Outputs for the initial inputs (raises ``ValueError`` / ``AssumptionViolation``
        when it has none)."""
        ...

    def move(self, inputs: Mapping[str, Any]) -> Mapping[str, int | bool]:
        """Outputs for the next inputs (raises ``AssumptionViolation`` when they break an
        assumption it relies on)."""
        ...

    def reset(self) -> None:
        """Forgets the memory: the next call is :meth:`initial` again."""
        ...


def check_controller(kind: str) -> None:
    """Raises ``ValueError`` unless `kind` is one of :data:`CONTROLLERS`."""
    if kind not in CONTROLLERS:
        raise ValueError(f"controller must be one of {', '.join(CONTROLLERS)}, got {kind!r}")


@functools.lru_cache(maxsize=16)
def game_spec(params: WorkCellParams) -> Spec:
    """The work-delivery game of `params`, generated once per parameters in this process."""
    return generate(params)


@functools.lru_cache(maxsize=16)
def solved(params: WorkCellParams, strategy: str = "default") -> Strategy:
    """The synthesized strategy for a game (solved once per parameters in this process).

    ``"default"`` is ``synthesis.strategy.synthesize(game_spec(params))``; the other names add
    the move preferences of ``hri_sim.game.motion`` (still winning strategies).

    Raises:
        synthesis.strategy.Unrealizable: The game has no winning strategy.
    """
    if strategy == "default":
        return synthesize(game_spec(params))
    return synthesize_for(game_spec(params), strategy, params)


def controller_for(params: WorkCellParams, kind: str, strategy: str = "default") -> Controller:
    """A fresh controller (own memory) for the game.

    Args:
        params: The game.
        kind: ``"synthesized"`` or ``"naive"``.
        strategy: Preference set of the synthesized strategy (``hri_sim.game.motion.STRATEGIES``).

    Raises:
        ValueError: Unknown kind.
        synthesis.strategy.Unrealizable: ``"synthesized"`` for a game without a winning strategy.
    """
    check_controller(kind)
    if kind == "synthesized":
        return Strategy(solved(params, strategy).transducer)
    return NaiveController.for_spec(game_spec(params))


def monitor_for(params: WorkCellParams) -> Monitor:
    """The runtime monitor; its response bound comes from the solved game when it is won."""
    spec = game_spec(params)
    try:
        solution = solved(params).transducer.solution
    except Unrealizable:  # e.g. the naive controller from an unwinnable initial backlog
        solution = None
    return Monitor(spec, response_bound=default_response_bound(spec, solution))


def pure_controller(spec: Spec, kind: str) -> tuple[PureController, Any]:
    """(pure controller, the solver's solution or None) for the abstract game of `spec`.

    Raises:
        ValueError: Unknown kind, an unrealizable spec (``"synthesized"``) or a spec that is
            not a work-delivery game (``"naive"``); the message says which.
    """
    check_controller(kind)
    if kind == "synthesized":
        return synthesized_controller(spec)
    return NaiveController.for_spec(spec).pure(), solve(compile_spec(spec))


# --------------------------------------------------------------------------- recovery


class Recovering:
    """A controller plus what the episode does after a broken assumption.

    After an assumption violation the wrapped controller first tries its own ``recover`` (the
    synthesized strategy's move back into its winning region, after which the guarantee holds
    again while the assumptions do). When it has none, or the play has left the winning
    region, :func:`fallback_move` drives the robot until the inputs satisfy ENV_INIT at the
    Inventory again, and the controller restarts. :attr:`mode` says who chose the last outputs:
    the controller's own mode, ``"recovered"`` or ``"fallback"``.

    Args:
        controller: The controller to run.
        params: The game (for the fallback).
        mode: The mode of the controller's own answers (``"strategy"``, ``"naive"``...).
        emit: ``emit(kind, text, level)`` for the episode's events.
    """

    def __init__(self, controller: Controller, params: WorkCellParams, *, mode: str,
                 emit: Callable[[str, str, str], None]) -> None:
        self.controller = controller
        self.params = params
        self.own_mode = mode
        self.mode = mode
        self.emit = emit
        self.broken = False

    def reset(self) -> None:
        """Restarts the wrapped controller."""
        self.controller.reset()
        self.broken = False
        self.mode = self.own_mode

    def initial(self, inputs: Mapping[str, Any]) -> dict[str, int]:
        """Outputs for the initial inputs."""
        try:
            return self._own(self.controller.initial(inputs))
        except (AssumptionViolation, ValueError) as e:  # ENV_INIT broken / not winning
            return self._break(inputs, e)

    def move(self, inputs: Mapping[str, Any]) -> dict[str, int]:
        """Outputs for the next inputs."""
        if not self.broken:
            try:
                return self._own(self.controller.move(inputs))
            except AssumptionViolation as e:
                recovered = self._recover(inputs, e)
                return recovered if recovered is not None else self._break(inputs, e)
            except RuntimeError as e:
                return self._break(inputs, e)
        if int(inputs["RS"]) == 0 and not inputs["HF"]:
            try:
                self.controller.reset()
                out = self._own(self.controller.initial(inputs))
            except (AssumptionViolation, ValueError):  # ENV_INIT not met yet / not winning
                pass
            else:
                self.broken = False
                self.emit("controller", "strategy restarted from ENV_INIT", "warn")
                return out
        self.mode = "fallback"
        return fallback_move(inputs, self.params)

    def _own(self, outputs: Mapping[str, Any]) -> dict[str, int]:
        self.mode = self.own_mode
        return dict(outputs)

    def _recover(self, inputs: Mapping[str, Any], e: AssumptionViolation
                 ) -> dict[str, int] | None:
        """The controller's own answer to a broken assumption, if it can get back into Z.

        ``Strategy.recover`` picks a SYS_TRANS move into the winning region; None when the
        play has left the winning region (or the controller cannot recover, e.g. naive).
        """
        recover = getattr(self.controller, "recover", None)  # optional: only strategies have it
        if recover is None:
            return None
        try:
            out = dict(recover(inputs))
        except ValueError:
            return None
        self.emit("controller", f"assumption broken ({e.clause.describe()}); the "
                  "strategy continues from its winning region", "warn")
        self.mode = "recovered"
        return out

    def _break(self, inputs: Mapping[str, Any], e: Exception) -> dict[str, int]:
        if not self.broken:
            self.emit("controller", f"strategy stopped: {e}; fallback until ENV_INIT "
                      "holds again", "warn")
        self.broken = True
        self.mode = "fallback"
        return fallback_move(inputs, self.params)


def fallback_move(inputs: Mapping[str, Any], params: WorkCellParams) -> dict[str, int]:
    """A legal move after the assumptions broke (the strategy has none).

    One cell toward the Inventory with a full hand or a comfortable backlog (to restart the
    strategy there), toward the worker when her backlog runs low; never into a cell where a
    person is seen.
    """
    n = params.positions
    here = int(inputs["RS"])
    low = params.initial_backlog[0] if params.initial_backlog else params.bl_max // 3
    target = 0 if (inputs["HF"] or int(inputs["BL"]) >= low) else n
    if here == target:
        return {"Go": here}
    nxt = here + (1 if target > here else -1)
    if 1 <= nxt < n and inputs.get(f"O{nxt}", False):
        return {"Go": here}
    return {"Go": nxt}
