"""``gr1-synth solve``: output, JSON fields, exit codes, input errors without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from shared_data import REFERENCE

from synthesis.cli import main

REALIZABLE = """[INPUT]
a
[OUTPUT]
b
[SYS_TRANS]
b' <-> a'
[SYS_LIVENESS]
b | !a
"""

UNREALIZABLE = """[INPUT]
a
[OUTPUT]
b
[SYS_TRANS]
b' <-> !b
[SYS_LIVENESS]
b & b'
"""

# default: for a = FALSE no initial b exists (SYS_INIT a) -> unrealizable;
# robotics: the only initial states have a = TRUE and win -> realizable
ROBOTICS_ONLY = """[INPUT]
a
[OUTPUT]
b
[SYS_INIT]
a
"""

BAD_INPUTS = {
    "unknown_section.structuredslugs": ("[INPUT]\na\n[FOO]\na\n", 3),
    "unbalanced.structuredslugs": ("[INPUT]\na\n[OUTPUT]\nb\n[SYS_TRANS]\n(a & b\n", 6),
    "undeclared.structuredslugs": ("[INPUT]\na\n[SYS_TRANS]\nq\n", 4),
    "empty_range.structuredslugs": ("[INPUT]\nx:5...2\n", 2),
    "bool_compare.structuredslugs": ("[INPUT]\na\n[SYS_TRANS]\na < 3\n", 4),
    "duplicate.structuredslugs": ("[INPUT]\na\n[OUTPUT]\na\n", 4),
    "primed_output.structuredslugs": ("[INPUT]\na\n[OUTPUT]\nb\n[ENV_TRANS]\nb'\n", 6),
    "output_in_env_init.structuredslugs": ("[INPUT]\na\n[OUTPUT]\nb\n[ENV_INIT]\nb\n", 6),
}


def _write(tmp_path: Path, name: str, text: str | bytes) -> str:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return str(path)


def test_realizable_spec_exits_0_with_readable_line(tmp_path: Path, capsys) -> None:
    spec = _write(tmp_path, "ok.structuredslugs", REALIZABLE)
    assert main(["solve", spec]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{spec}: realizable")
    assert out.count("\n") == 1


def test_json_fields(tmp_path: Path, capsys) -> None:
    spec = _write(tmp_path, "ok.structuredslugs", REALIZABLE)
    bad = _write(tmp_path, "no.structuredslugs", UNREALIZABLE)
    assert main(["solve", "--json", spec, bad]) == 3
    lines = capsys.readouterr().out.splitlines()
    first, second = (json.loads(x) for x in lines)
    assert first["file"] == spec and first["realizable"] is True
    assert second["file"] == bad and second["realizable"] is False
    for key in ("seconds", "nodes_winning", "nodes_env_trans", "nodes_sys_trans", "bits",
                "winning_states", "legal_states", "backend"):
        assert key in first
    assert 0 < first["seconds"] < 10
    assert first["bits"] == 2 and first["legal_states"] == 4


def test_reference_game_json(capsys) -> None:
    if not REFERENCE.exists():
        pytest.skip("shared reference folder absent")
    assert main(["solve", "--json", str(REFERENCE)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["realizable"] is True
    assert report["winning_states"] == 30_180 and report["legal_states"] == 47_616
    assert report["bits"] == 16


def test_robotics_flag(tmp_path: Path, capsys) -> None:
    spec = _write(tmp_path, "rob.structuredslugs", ROBOTICS_ONLY)
    assert main(["solve", spec]) == 3
    assert main(["solve", "--robotics", spec]) == 0
    out = capsys.readouterr().out
    assert "UNREALIZABLE (default semantics)" in out and "realizable (robotics semantics)" in out


@pytest.mark.parametrize("name", sorted(BAD_INPUTS))
def test_input_errors_name_file_and_line(tmp_path: Path, capsys, name: str) -> None:
    text, line = BAD_INPUTS[name]
    bad = _write(tmp_path, name, text)
    good = _write(tmp_path, "ok.structuredslugs", REALIZABLE)
    assert main(["solve", "--json", bad, good]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.startswith(f"{bad}:{line}:"), err
    assert "Traceback" not in captured.err
    first, second = (json.loads(x) for x in captured.out.splitlines())
    assert first == {"file": bad, "error": err}
    assert second["realizable"] is True  # processing continued with the next spec


def test_missing_and_binary_files(tmp_path: Path, capsys) -> None:
    missing = str(tmp_path / "nope.structuredslugs")
    binary = _write(tmp_path, "garbage.slugsin", bytes(range(256)) * 4)
    assert main(["solve", missing, binary]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2
    assert err[0].startswith(f"{missing}:") and "cannot read" in err[0]
    assert err[1].startswith(f"{binary}:")


def test_module_entry_point_has_no_traceback(tmp_path: Path) -> None:
    bad = _write(tmp_path, "bad.structuredslugs", "[INPUT]\nx:5...2\n")
    proc = subprocess.run([sys.executable, "-m", "synthesis", "solve", bad],
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"{bad}:2:")
    assert "Traceback" not in proc.stderr


def test_input_error_outranks_unrealizable(tmp_path: Path, capsys) -> None:
    no = _write(tmp_path, "no.structuredslugs", UNREALIZABLE)
    bad = _write(tmp_path, "bad.structuredslugs", "[INPUT]\nx:5...2\n")
    assert main(["solve", no, bad]) == 2
    out = capsys.readouterr().out
    assert out.startswith(f"{no}: UNREALIZABLE")


# A spec error found after parsing names no line: `PATH: message`, never `PATH:0: message`.
_CLASH = ("variables x:0...3 and x@1 would share the bit 'x@1' (Slugs' bit names); rename one")


def _clash(*args: object, **kwargs: object) -> object:
    from synthesis.spec import SpecError

    raise SpecError(_CLASH)


@pytest.mark.parametrize("command", ["solve", "check", "strategy", "core", "counter"])
def test_spec_error_after_parsing_names_the_file_without_line(
        tmp_path: Path, capsys, monkeypatch, command: str) -> None:
    import synthesis.core
    import synthesis.counter
    import synthesis.game
    import synthesis.strategy
    import synthesis.wellformed

    monkeypatch.setattr(synthesis.game, "compile_spec", _clash)  # solve
    monkeypatch.setattr(synthesis.wellformed, "check_spec", _clash)
    monkeypatch.setattr(synthesis.strategy, "synthesize", _clash)
    monkeypatch.setattr(synthesis.core, "unrealizable_core", _clash)
    monkeypatch.setattr(synthesis.counter, "counterstrategy", _clash)
    spec = _write(tmp_path, "ok.structuredslugs", REALIZABLE)
    assert main([command, spec]) == 2
    err = capsys.readouterr().err
    assert err == f"{spec}: {_CLASH}\n"


def test_format_error_keeps_locations() -> None:
    from synthesis.cmd_solve import format_error
    from synthesis.parser import SpecSyntaxError
    from synthesis.spec import SpecError

    assert format_error("f.txt", SpecError("empty")) == "f.txt: empty"
    assert format_error("f.txt", SpecSyntaxError("f.txt", 3, 2, "bad")) == "f.txt:3:2: bad"
    assert format_error("f.txt", SpecError("g.txt:7: bad")) == "g.txt:7: bad"
    assert format_error("f.txt", FileNotFoundError(2, "No such file")) == \
        "f.txt:0: cannot read file: No such file"


VACUOUS_LIVENESS = """[INPUT]
x
[OUTPUT]
y
[ENV_TRANS]
x -> x'
x' -> x
[ENV_INIT]
x
[ENV_LIVENESS]
!x
[SYS_LIVENESS]
y
"""


@pytest.mark.parametrize("text, vacuous", [(REALIZABLE, False), (UNREALIZABLE, False),
                                           (VACUOUS_LIVENESS, True),
                                           (REALIZABLE + "[ENV_INIT]\na & !a\n", True)])
def test_vacuity_on_the_solved_game_matches_the_env_only_check(
        tmp_path: Path, text: str, vacuous: bool) -> None:
    """``solve`` decides vacuity on the game it just solved; the answer is the one a separate
    compilation of the environment's lines gives."""
    from synthesis.game import compile_spec
    from synthesis.parser import parse_file
    from synthesis.vacuity import vacuity_warning

    spec = tmp_path / "s.structuredslugs"
    spec.write_text(text)
    game = compile_spec(parse_file(str(spec)))
    on_game, separate = vacuity_warning(str(spec), game), vacuity_warning(str(spec))
    assert on_game == separate
    assert (on_game is not None) == vacuous


def test_solve_parses_and_compiles_each_spec_once(tmp_path: Path, capsys, monkeypatch) -> None:
    """The vacuity warning reuses the solved game: one parse and one BDD manager per spec."""
    import synthesis.bdd as bdd_module
    import synthesis.parser as parser_module

    counts = {"parse": 0, "manager": 0}
    parse, make = parser_module.parse_file, bdd_module.make_manager

    def counted_parse(*a, **k):
        counts["parse"] += 1
        return parse(*a, **k)

    def counted_make(*a, **k):
        counts["manager"] += 1
        return make(*a, **k)

    monkeypatch.setattr(parser_module, "parse_file", counted_parse)
    monkeypatch.setattr(bdd_module, "make_manager", counted_make)
    import synthesis.encoding as encoding_module

    monkeypatch.setattr(encoding_module, "make_manager", counted_make, raising=False)
    paths = []
    for k, text in enumerate((REALIZABLE, VACUOUS_LIVENESS)):
        paths.append(tmp_path / f"s{k}.structuredslugs")
        paths[-1].write_text(text)
    assert main(["solve", *map(str, paths)]) == 0
    err = capsys.readouterr().err
    assert f"{paths[1]}: warning: vacuous" in err and f"{paths[0]}: warning" not in err
    assert counts == {"parse": 2, "manager": 2}


def test_no_bdd_backend_is_one_clear_line(tmp_path: Path) -> None:
    """Without dd the CLI says what is missing, exit 1, no traceback."""
    spec = tmp_path / "s.structuredslugs"
    spec.write_text(REALIZABLE)
    code = (
        "import sys\n"
        "class NoDD:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name == 'dd' or name.startswith('dd.'):\n"
        "            raise ImportError('dd blocked for this test')\n"
        "        return None\n"
        "sys.meta_path.insert(0, NoDD())\n"
        "from synthesis.cli import main\n"
        f"sys.exit(main(['solve', {str(spec)!r}]))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stderr.startswith("gr1-synth: no BDD backend: install dd"), done.stderr
