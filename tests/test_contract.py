"""The package's exact contract: the top-level entry points, the exception base, import rules."""

from __future__ import annotations

import ast
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_import_hri_sim_is_cheap() -> None:
    code = ("import sys, hri_sim; heavy = [m for m in ('mujoco', 'dd', 'synthesis', 'numpy', "
            "'rerun', 'hri_sim.loop') if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60).stdout.strip()
    assert out == ""


@pytest.mark.parametrize("command", ["run", "campaign", "model", "scenarios"])
def test_subcommand_help_loads_no_numerics(command: str) -> None:
    code = "\n".join([
        "import sys",
        "from hri_sim.cli import main",
        "try:",
        f"    main([{command!r}, '--help'])",
        "except SystemExit:",
        "    pass",
        "heavy = [m for m in ('mujoco', 'dd', 'numpy', 'rerun', 'hri_sim.loop.scenario')",
        "         if m in sys.modules]",
        "print(','.join(heavy), file=sys.stderr)"])
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, timeout=60)
    assert "usage:" in proc.stdout
    assert proc.stderr.strip() == "", f"hri-sim {command} --help imported {proc.stderr.strip()}"


def test_run_episode_and_load_scenario_from_the_package() -> None:
    import mujoco

    from hri_sim import load_scenario, run_episode
    from hri_sim.loop.episode import EpisodeSummary

    params = inspect.signature(run_episode).parameters
    assert [(n, p.default) for n, p in list(params.items())[1:]] == [
        ("seed", 0), ("duration", None), ("controller", "synthesized"), ("observers", ())]
    assert all(p.kind is p.KEYWORD_ONLY for p in list(params.values())[1:])

    class Probe:  # only one hook: the others are optional
        def __init__(self) -> None:
            self.calls = 0
            self.kinds: set[tuple[type, type]] = set()
            self.times: list[float] = []

        def on_physics(self, world: object, t: float) -> None:
            self.calls += 1
            self.kinds.add((type(world.model), type(world.data)))  # type: ignore[attr-defined]
            self.times.append(t)

    probe = Probe()
    scenario = load_scenario(ROOT / "scenarios" / "paper_bl30.toml")
    summary = run_episode(scenario, duration=3.0, observers=[probe])
    assert isinstance(summary, EpisodeSummary)
    assert summary.seed == 0 and summary.controller == "synthesized"
    assert summary.sim_seconds == pytest.approx(3.0, abs=0.05)
    assert probe.calls > 10 and probe.kinds == {(mujoco.MjModel, mujoco.MjData)}
    assert probe.times == sorted(probe.times) and probe.times[-1] <= summary.sim_seconds + 1e-9


def _exception_classes() -> list[type]:
    import importlib
    import pkgutil

    import hri_sim

    found: dict[str, type] = {}
    for info in pkgutil.walk_packages(hri_sim.__path__, "hri_sim."):
        if info.name.endswith("__main__"):  # running it is the CLI
            continue
        module = importlib.import_module(info.name)
        for obj in vars(module).values():
            if (isinstance(obj, type) and issubclass(obj, BaseException)
                    and obj.__module__.startswith("hri_sim")):
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return list(found.values())


def test_every_hri_sim_exception_is_an_hri_sim_error() -> None:
    from hri_sim import HriSimError
    from hri_sim.errors import ControllerError, ParamsError, ScenarioError
    from hri_sim.game.params import ParamsError as OldHome
    from hri_sim.loop.scenario import ScenarioError as OldScenarioHome

    classes = _exception_classes()
    assert len(classes) >= 8
    # Ctrl-C stays a KeyboardInterrupt (campaign.CampaignInterrupted): not an error to catch
    errors = [c for c in classes if not issubclass(c, KeyboardInterrupt)]
    assert [c for c in errors if not issubclass(c, HriSimError)] == []
    assert OldHome is ParamsError and OldScenarioHome is ScenarioError
    # the built-in bases callers catch today are kept
    assert issubclass(ParamsError, ValueError) and issubclass(ScenarioError, ValueError)
    assert issubclass(ControllerError, RuntimeError)


# ------------------------------------------------------------------------- import rules


def _imports(path: Path) -> set[str]:
    """Every module named by an import statement of `path` (anywhere in the file)."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level:
            raise AssertionError(f"{path}: relative import; use the absolute module name")
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == "import_module" and node.args
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
            names.add(node.args[0].value)
    return names


def _offenders(folder: str, forbidden: tuple[str, ...]) -> list[str]:
    out = []
    for path in sorted((ROOT / folder).rglob("*.py")):
        for name in sorted(_imports(path)):
            if any(name == f or name.startswith(f + ".") for f in forbidden):
                out.append(f"{path.relative_to(ROOT)} imports {name}")
    return out


@pytest.mark.parametrize(("folder", "forbidden"), [
    ("synthesis", ("hri_sim", "mujoco", "dm_control", "rerun")),
    ("hri_sim/game", ("mujoco", "dm_control", "hri_sim.cell", "hri_sim.loop", "hri_sim.cli",
                      "rerun")),
    ("hri_sim/cell", ("synthesis", "hri_sim.game", "hri_sim.loop", "hri_sim.cli", "rerun")),
])
def test_import_rules(folder: str, forbidden: tuple[str, ...]) -> None:
    assert _offenders(folder, forbidden) == []


def test_only_the_recorder_package_imports_rerun() -> None:
    users = {str(p.relative_to(ROOT)) for folder in ("hri_sim", "synthesis")
             for p in (ROOT / folder).rglob("*.py")
             if any(n == "rerun" or n.startswith("rerun.") for n in _imports(p))}
    assert users == {f"hri_sim/loop/recorder/{m}.py" for m in ("__init__", "buffers", "scene")}


def test_the_rule_checker_sees_imports_inside_functions(tmp_path: Path) -> None:
    f = tmp_path / "m.py"
    f.write_text("def f():\n    import mujoco.viewer\n    from synthesis import spec\n",
                 encoding="utf-8")
    assert {"mujoco.viewer", "synthesis", "synthesis.spec"} <= _imports(f)


def test_only_world_and_robot_import_mujoco() -> None:
    users = {str(p.relative_to(ROOT)) for p in (ROOT / "hri_sim").rglob("*.py")
             if any(n.split(".")[0] in ("mujoco", "dm_control") for n in _imports(p))}
    # the World's parts (issue 12's split of world.py: scene composition, items, geometry)
    world_parts = {"hri_sim/cell/scene.py", "hri_sim/cell/items.py", "hri_sim/cell/geometry.py"}
    assert users <= {"hri_sim/cell/world.py", "hri_sim/cell/robot.py", *world_parts}
    assert "hri_sim/cell/world.py" in users
