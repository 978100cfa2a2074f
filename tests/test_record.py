"""synthesis.record.Record behaves as the frozen/mutable dataclass it stands for."""

from __future__ import annotations

import copy
import dataclasses
import pickle

import pytest

from synthesis.expr import BinOp, Bit, Var
from synthesis.record import Record, as_dict, field
from synthesis.spec import Clause, Spec, Variable


class Point(Record, frozen=True):
    """A frozen record with a default."""

    x: int
    y: int = 0


@dataclasses.dataclass(frozen=True)
class PointDC:
    """The same as a dataclass."""

    x: int
    y: int = 0


class One(Record, frozen=True):
    """One field: compared and hashed as a 1-tuple, as dataclasses do."""

    v: int


@dataclasses.dataclass(frozen=True)
class OneDC:
    """The same as a dataclass."""

    v: int


class Bag(Record):
    """A mutable record with factories and a field left out of init, repr and comparisons."""

    name: str
    items: list[int] = field(default_factory=list)
    seen: dict[str, int] = field(default_factory=dict, init=False, repr=False, compare=False)


class Ident(Record, frozen=True, eq=False):
    """Identity semantics."""

    a: int


class Checked(Record, frozen=True):
    """__post_init__ runs after the fields are set."""

    lo: int
    hi: int

    def __post_init__(self) -> None:
        if self.lo > self.hi:
            raise ValueError("empty")


def test_frozen_record_matches_the_dataclass() -> None:
    p, d = Point(1, 2), PointDC(1, 2)
    assert repr(p) == repr(d).replace("PointDC", "Point")
    assert p == Point(1, 2) and p != Point(1, 3) and Point(1) == Point(1, 0)
    assert (p == d) is False and p.__eq__(d) is NotImplemented
    assert hash(p) == hash(d) == hash((1, 2))
    assert hash(One(5)) == hash(OneDC(5)) == hash((5,))
    assert Point.__match_args__ == PointDC.__match_args__ == ("x", "y")
    assert Point(x=3).y == 0 and Point.y == 0
    with pytest.raises(dataclasses.FrozenInstanceError, match="cannot assign to field 'x'"):
        p.x = 5  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError, match="cannot delete field 'y'"):
        del p.y  # type: ignore[misc]
    with pytest.raises(TypeError):
        Point()  # type: ignore[call-arg]
    match p:
        case Point(a, b):
            assert (a, b) == (1, 2)


def test_mutable_record_matches_the_dataclass() -> None:
    a, b = Bag("a"), Bag("a")
    assert a.items == [] and a.items is not b.items
    assert a.seen == {}
    a.seen["x"] = 1
    assert a == b  # `seen` is not compared
    assert repr(a) == "Bag(name='a', items=[])"
    assert Bag.__hash__ is None
    a.name = "c"
    assert a != b
    assert Bag("z", [1]).items == [1]
    with pytest.raises(TypeError):
        Bag("a", [], {})  # type: ignore[call-arg]


def test_identity_and_post_init() -> None:
    i = Ident(1)
    assert i == i and {i: 1}[i] == 1
    assert Ident(1) != Ident(1)
    with pytest.raises(ValueError, match="empty"):
        Checked(2, 1)
    assert Checked(1, 2).hi == 2


def test_dataclasses_functions_work_on_records() -> None:
    p = Point(1, 2)
    assert dataclasses.is_dataclass(p) and dataclasses.is_dataclass(Point)
    assert [f.name for f in dataclasses.fields(p)] == ["x", "y"]
    assert dataclasses.replace(p, y=7) == Point(1, 7)
    assert dataclasses.asdict(p) == {"x": 1, "y": 2} == as_dict(p)
    assert dataclasses.astuple(p) == (1, 2)
    assert [f.name for f in dataclasses.fields(Bag)] == ["name", "items", "seen"]
    assert dataclasses.fields(Bag)[2].init is False
    assert dataclasses.replace(Bag("a", [1]), name="b") == Bag("b", [1])
    assert Point.__dataclass_params__.frozen and not Bag.__dataclass_params__.frozen
    clause = Clause(Var("a"), 3, "lbl", "a")
    assert dataclasses.replace(clause, line=4) == Clause(Var("a"), 4, "lbl", "a")


def test_pickle_and_copy_of_package_records() -> None:
    spec = Spec(env_vars=(Variable.boolean("a"),), sys_vars=(Variable.integer("x", 0, 3),),
                sys_safety=(Clause(BinOp("&", Var("a"), Bit("x", 1, 0, 3, True)), 2),))
    for other in (pickle.loads(pickle.dumps(spec)), copy.deepcopy(spec), copy.copy(spec)):
        assert other == spec and hash(other) == hash(spec)
        assert other.var("x") == Variable("x", 0, 3, False)
    assert repr(Var("a")) == "Var(name='a', primed=False)"
    assert "_by_name" not in repr(spec)
    assert spec.replace(source="f") != spec


def test_solve_path_classes_are_records_not_dataclass_made() -> None:
    """The point of Record: no class on the solve path is made by dataclasses at import."""
    from synthesis import encoding, expr, fixpoint, game, parser, spec
    from synthesis.cmd_solve import SolveReport

    for module in (encoding, expr, fixpoint, game, spec, parser.infix, parser.prefix,
                   parser.reader, parser.source):
        for value in vars(module).values():
            if isinstance(value, type) and value.__module__ == module.__name__ and \
                    "__dataclass_fields__" in value.__dict__:
                assert issubclass(value, Record), value
    assert issubclass(SolveReport, Record)
