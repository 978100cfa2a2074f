"""Start-up hygiene of the solver CLI: what it imports (speed itself is benchmarked, not tested)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

TINY = """[INPUT]
x

[OUTPUT]
y

[SYS_TRANS]
y' <-> x

[SYS_LIVENESS]
y | !y
"""


def _python(code: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          timeout=120, check=False)


def test_solve_does_not_import_networkx(tmp_path: Path) -> None:
    spec = tmp_path / "tiny.structuredslugs"
    spec.write_text(TINY)
    code = (
        "import sys\n"
        "from synthesis.cli import main\n"
        f"rc = main(['solve', {str(spec)!r}])\n"
        "assert rc == 0, rc\n"
        "assert 'networkx' not in sys.modules, 'networkx imported'\n"
        "assert 'dd.cudd' in sys.modules or 'dd.autoref' in sys.modules\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert "realizable" in done.stdout


def test_networkx_still_importable_after_backend() -> None:
    code = (
        "import sys\n"
        "from synthesis.bdd import make_manager\n"
        "make_manager()\n"
        "assert 'networkx' not in sys.modules\n"
        "import networkx\n"
        "assert networkx.MultiDiGraph\n"
        "assert not any(type(f).__name__ == '_DeferOptional' for f in sys.meta_path)\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr


def test_networkx_imported_first_is_used_by_dd() -> None:
    code = (
        "import networkx\n"
        "from synthesis.bdd import import_backend\n"
        "import_backend('cudd')\n"
        "import dd._utils\n"
        "assert dd._utils.import_module('networkx') is networkx\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr


# Modules the `solve` path must not load: their features are unused there (import-graph check;
# start-up time itself is measured by scripts/bench_startup.py).
NOT_ON_SOLVE_PATH = (
    "networkx",
    "astutils", "ply",  # dd._parser: dd's string expressions (BDD.add_expr)
    "shelve", "json",  # dd._copy (json only with --json)
    "synthesis.wellformed", "synthesis.core",  # `gr1-synth check` / `core`; solve: vacuity only
    "dataclasses", "inspect",  # the solve path's value classes are synthesis.record.Record
    "pathlib", "shutil",  # os.path in the parser; argparse told the terminal width (cli.py)
    "linecache", "tokenize",  # traceback (deferred): logging needs it only to format exceptions
)


def _solve_code(spec: Path, *, via: str = "synthesis.cli") -> str:
    return (
        "import sys\n"
        "pre = set(sys.modules)  # what the interpreter and site (e.g. an editable install's\n"
        "# import hook, which imports pathlib) loaded before us\n"
        f"from {via} import main\n"
        f"rc = main(['solve', {str(spec)!r}])\n"
        "assert rc == 0, rc\n"
        "from synthesis.bdd import deferred_modules\n"
        f"loaded = [m for m in {NOT_ON_SOLVE_PATH!r} if m in sys.modules and m not in pre]\n"
        "assert not loaded, loaded\n"
        "from synthesis.bdd import _DEFERRED_WITH_CUDD\n"
        "assert deferred_modules() == sorted(_DEFERRED_WITH_CUDD), deferred_modules()\n"
        "assert 'dd.cudd' in sys.modules\n"
    )


def test_solve_path_imports_only_what_it_needs(tmp_path: Path) -> None:
    spec = tmp_path / "tiny.structuredslugs"
    spec.write_text(TINY)
    done = _python(_solve_code(spec))
    assert done.returncode == 0, done.stderr
    assert "realizable" in done.stdout


def test_python_m_synthesis_solve_imports_only_what_it_needs(tmp_path: Path) -> None:
    """The same through ``python -m synthesis`` (runpy) and with a vacuous spec (the warning)."""
    spec = tmp_path / "vacuous.structuredslugs"
    spec.write_text(TINY + "\n[ENV_INIT]\nx & !x\n")
    probe = tmp_path / "probe.py"
    probe.write_text(
        "import sys\n"
        "pre = set(sys.modules)  # loaded by the interpreter and site, not by the solve path\n"
        "import atexit, runpy\n"
        "def check():\n"
        "    from synthesis.bdd import deferred_modules\n"
        f"    loaded = [m for m in {NOT_ON_SOLVE_PATH!r} if m in sys.modules and m not in pre]\n"
        "    print('LOADED', loaded, 'DEFERRED', deferred_modules(), file=sys.stderr)\n"
        "atexit.register(check)\n"
        f"sys.argv = ['synthesis', 'solve', {str(spec)!r}]\n"
        "runpy.run_module('synthesis', run_name='__main__', alter_sys=True)\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, str(probe)], capture_output=True, text=True, env=env,
                          timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert "warning: vacuous" in done.stderr
    from synthesis.bdd import _DEFERRED_WITH_CUDD

    assert f"LOADED [] DEFERRED {sorted(_DEFERRED_WITH_CUDD)}" in done.stderr, done.stderr


def test_dd_features_work_after_deferred_import(tmp_path: Path) -> None:
    """dd's features that use the deferred modules still work, and so do those modules."""
    code = (
        "import sys, types\n"
        "from synthesis.bdd import deferred_modules, import_backend, make_manager\n"
        "cudd = import_backend('cudd')\n"
        "assert 'dd._parser' in deferred_modules()\n"
        "m = make_manager()\n"
        "m.declare('x', 'y')\n"
        "u = m.add_expr(r'x /\\ ~ y')\n"  # dd._parser, astutils, ply
        "assert u == m.var('x') & ~m.var('y')\n"
        "assert m.to_expr(u)\n"
        "assert list(m.pick_iter(u)) == [{'x': True, 'y': False}]\n"  # dd.bdd
        f"path = {str(tmp_path / 'u.json')!r}\n"
        "m.dump(path, [u])\n"  # dd._copy (json)
        "assert m.load(path) == [u]\n"
        "import dd.autoref\n"
        "other = dd.autoref.BDD()\n"
        "other.declare('x', 'y')\n"
        "v = m.copy(u, other)\n"  # dd._copy, dd.autoref
        "assert v == other.add_expr(r'x /\\ ~ y')\n"
        "import pickle, pprint\n"
        "assert pickle.loads(pickle.dumps({'a': (1, 2)})) == {'a': (1, 2)}\n"
        "from pickle import HIGHEST_PROTOCOL\n"
        "assert pprint.pformat([1]) == '[1]'\n"
        "import shlex, subprocess, textwrap\n"
        "assert shlex.split('a b') == ['a', 'b'] and textwrap.dedent('  x') == 'x'\n"
        "assert 'run' in dir(subprocess)\n"
        "assert subprocess.run([sys.executable, '-c', 'pass']).returncode == 0\n"
        "import traceback\n"
        "try:\n"
        "    1 / 0\n"
        "except ZeroDivisionError:\n"
        "    assert 'ZeroDivisionError' in traceback.format_exc()\n"
        "assert deferred_modules() == [], deferred_modules()\n"
        "from synthesis.bdd import _DEFERRED_WITH_CUDD\n"
        "for name in _DEFERRED_WITH_CUDD:\n"
        "    mod = sys.modules[name]\n"
        "    assert type(mod) is types.ModuleType, name\n"
        "    assert type(mod.__loader__).__name__ == 'SourceFileLoader', name\n"
        "    package, _, leaf = name.rpartition('.')\n"
        "    assert not package or getattr(sys.modules[package], leaf) is mod, name\n"
        "assert not any(type(f).__module__ == 'synthesis.bdd' for f in sys.meta_path)\n"
        "try:\n"
        "    sys.modules['dd._copy'].no_such_name\n"
        "except AttributeError:\n"
        "    pass\n"
        "else:\n"
        "    raise AssertionError('missing attribute found')\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr


def test_modules_imported_before_dd_are_not_deferred() -> None:
    code = (
        "import pickle\n"
        "from synthesis.bdd import deferred_modules, import_backend\n"
        "import_backend('cudd')\n"
        "assert 'pickle' not in deferred_modules(), deferred_modules()\n"
        "import dd.cudd\n"
        "assert dd.cudd.pickle is pickle\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr
