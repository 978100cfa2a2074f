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
    "argparse", "gettext", "locale",  # plain `solve` command lines: cmd_solve.simple_args
    "synthesis.parser.writer",  # only for writing specs (synthesis.parser's lazy names)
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


_WORDS = ("a.structuredslugs", "b", "--robotics", "--json", "--reorder", "never", "always",
          "--reorder=compile", "--reorder=bad", "bad", "-h", "--help", "--", "-", "--js", "",
          "--version", "solve", "--reorder=", "-1", "--robotics=1")


def test_simple_args_is_what_argparse_makes_or_none() -> None:
    """Every `solve` command line of up to four words from _WORDS: the light parser gives
    argparse's namespace, or None (argparse then parses it: help, errors, exit codes)."""
    import contextlib
    import io
    import itertools

    from synthesis.cli import _COMMANDS, build_parser
    from synthesis.cmd_solve import simple_args

    parser = build_parser("gr1-synth", "d", "synthesis", _COMMANDS, ["solve"])  # reusable
    fast = 0
    for k in range(5):
        for words in itertools.product(_WORDS, repeat=k):
            argv = ["solve", *words]
            light = simple_args(argv[1:])
            if light is None:
                continue
            fast += 1
            with contextlib.redirect_stderr(io.StringIO()), \
                    contextlib.redirect_stdout(io.StringIO()):
                full = parser.parse_args(argv)  # a SystemExit here fails the test
            assert vars(light) == vars(full), argv
            assert light == full and "specs" in light
    assert fast > 1000  # the common forms do take the light path
    assert simple_args(["a", "--json", "b"]) is None  # argparse: unrecognized arguments: b
    assert simple_args(["--reorder", "a"]) is None  # invalid choice
    assert simple_args([]) is None and simple_args(["--json"]) is None  # SPEC required


def test_solve_fallback_to_argparse_keeps_its_messages(tmp_path: Path) -> None:
    """Command lines the light parser leaves alone still get argparse's output and exit 2."""
    spec = tmp_path / "tiny.structuredslugs"
    spec.write_text(TINY)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for argv, words in ((["solve", str(spec), "--json", str(spec)], "unrecognized arguments"),
                        (["solve"], "the following arguments are required: SPEC"),
                        (["solve", "--reorder", "bad", str(spec)], "invalid choice: 'bad'")):
        done = subprocess.run([sys.executable, "-m", "synthesis", *argv], capture_output=True,
                              text=True, env=env, timeout=120, check=False)
        assert done.returncode == 2 and words in done.stderr, (argv, done.stderr)
        assert done.stderr.startswith("usage: gr1-synth "), done.stderr
    done = subprocess.run([sys.executable, "-m", "synthesis", "solve", "--rob", str(spec)],
                          capture_output=True, text=True, env=env, timeout=120, check=False)
    assert done.returncode == 0 and ": realizable (robotics semantics)" in done.stdout


def test_vacuity_check_reads_the_solved_game(tmp_path: Path) -> None:
    """`solve` checks vacuity on its own compiled game (one BDD manager per spec), with the
    verdict of the environment-only compilation the check otherwise makes."""
    from synthesis.game import compile_spec
    from synthesis.parser import parse_file
    from synthesis.vacuity import vacuity_warning

    texts = {"plain": TINY, "vacuous": TINY + "\n[ENV_INIT]\nx & !x\n",
             "trapped": TINY + "\n[ENV_TRANS]\n!x'\n[ENV_LIVENESS]\nx\n",
             "fair": TINY + "\n[ENV_TRANS]\nx' <-> !x\n[ENV_LIVENESS]\nx\n"}
    for name, text in texts.items():
        path = tmp_path / f"{name}.structuredslugs"
        path.write_text(text)
        alone = vacuity_warning(str(path))
        game = compile_spec(parse_file(str(path)))
        assert vacuity_warning(str(path), game) == alone, name
        assert (alone is None) == (name in ("plain", "fair")), name
    code = (
        "import sys\n"
        "import dd.cudd\n"
        "made = []\n"
        "class Counting(dd.cudd.BDD):\n"
        "    def __init__(self, *a, **k):\n"
        "        made.append(1)\n"
        "        super().__init__(*a, **k)\n"
        "dd.cudd.BDD = Counting\n"
        "from synthesis.cli import main\n"
        f"rc = main(['solve', {str(tmp_path / 'vacuous.structuredslugs')!r}])\n"
        "assert rc == 0, rc\n"
        "assert len(made) == 1, made\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert "warning: vacuous" in done.stderr


def test_infix_operators_match_as_their_regular_expressions() -> None:
    """The tokenizer's operator matcher (no regular expressions compiled at import) finds what
    matching each spelling as ``c1\\s*c2...`` in order finds, at every position."""
    import itertools
    import random
    import re

    from synthesis.parser.infix import _OPERATORS, _match_operator

    patterns = [(re.compile(r"\s*".join(re.escape(c) for c in spelling)), kind)
                for spelling, kind in _OPERATORS]

    def by_regex(s: str, i: int) -> tuple[str, int] | None:
        for pattern, kind in patterns:
            m = pattern.match(s, i)
            if m:
                return kind, m.end()
        return None

    alphabet = "<->&|/\\!=()[]~^+*a1 \t\u00a0\u2003"
    words = ["".join(chars) for n in (1, 2, 3) for chars in itertools.product(alphabet, repeat=n)]
    rng = random.Random(18)
    words += ["".join(rng.choices(alphabet, k=rng.randint(4, 9))) for _ in range(20_000)]
    for s in words:
        for i in range(len(s)):
            assert _match_operator(s, i) == by_regex(s, i), (s, i)


def test_exit_skips_the_final_collections_only_for_the_process_command_line(
        tmp_path: Path) -> None:
    """`main()` on the process's own command line registers gc.freeze to run at exit (the
    interpreter's last collections then skip what is loaded); `main(argv)` from a program
    leaves that program's exit alone."""
    spec = tmp_path / "tiny.structuredslugs"
    spec.write_text(TINY)
    code = (
        "import atexit, gc, sys\n"
        "registered = []\n"
        "real_register = atexit.register\n"
        "def register(func, *args, **kwargs):\n"
        "    registered.append(func)\n"
        "    return real_register(func, *args, **kwargs)\n"
        "atexit.register = register\n"
        "from synthesis.cli import main\n"
        f"assert main(['solve', {str(spec)!r}]) == 0\n"
        "assert gc.freeze not in registered, registered\n"
        f"sys.argv = ['gr1-synth', 'solve', {str(spec)!r}]\n"
        "assert main() == 0\n"
        "assert registered[-1] is gc.freeze, registered\n"
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count(": realizable") == 2


def test_record_init_is_compiled_on_first_use_only() -> None:
    """A record class's __init__ is compiled when first looked up; until then it is a
    descriptor on the class, and the compiled function is what a dataclass would have."""
    import dataclasses
    import inspect

    from synthesis.record import Record, _LazyInit, field

    class Point(Record, frozen=True):
        x: int
        y: int = 0
        tags: tuple[str, ...] = field(default_factory=tuple)

    assert type(Point.__dict__["__init__"]) is _LazyInit
    p = Point(1, tags=("a",))
    assert type(Point.__dict__["__init__"]) is not _LazyInit
    assert Point.__init__.__qualname__ == f"{Point.__qualname__}.__init__"
    assert (p.x, p.y, p.tags) == (1, 0, ("a",)) and list(vars(p)) == ["x", "y", "tags"]

    @dataclasses.dataclass(frozen=True)
    class Twin:
        x: int
        y: int = 0
        tags: tuple[str, ...] = dataclasses.field(default_factory=tuple)

    assert list(inspect.signature(Point).parameters) == list(inspect.signature(Twin).parameters)

    class Later(Record, frozen=True):
        a: int

    assert inspect.signature(Later).parameters["a"].annotation == "int"  # looked up: compiled
    assert type(Later.__dict__["__init__"]) is not _LazyInit
