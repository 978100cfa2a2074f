"""Value classes as :func:`dataclasses.dataclass` makes them, without its import-time cost.

The ``solve`` path defines two dozen small value classes (the expression AST, Spec, Clause,
Variable, parser tokens, the compiled game). As dataclasses each one costs about 0.5 ms to
create (``dataclasses`` compiles four to six methods per class with ``exec``) and the module
imports :mod:`inspect`; together about a quarter of a tiny spec's whole-process CPU time
(``scripts/bench_startup.py``). A :class:`Record` subclass is declared exactly like a dataclass
(annotated fields with defaults or :func:`field`), with the decorator's options as class
keywords::

    class Var(Record, frozen=True):
        name: str
        primed: bool = False

and gets what ``@dataclass(frozen=True)`` would give it, with the same semantics: ``__init__``
(fields in order, defaults, ``default_factory``, ``init=False`` fields, ``__post_init__``; the
only method compiled, once per class, when first looked up: classes a run never instantiates
skip it), ``__repr__`` (``Var(name='x', primed=False)``),
``__eq__`` (same class and equal field tuples, else ``NotImplemented``), ``__hash__`` (the hash
of the field tuple when frozen; unhashable when mutable; identity with ``eq=False``), frozen
``__setattr__``/``__delattr__`` raising :class:`dataclasses.FrozenInstanceError`,
``__match_args__``. A method the class body defines itself is kept, as dataclasses do. The
:mod:`dataclasses` functions (``fields``, ``replace``, ``asdict``, ``astuple``,
``is_dataclass``) work on records too: ``__dataclass_fields__``/``__dataclass_params__`` are
made on first access by building the equivalent dataclass (importing :mod:`dataclasses` only
then). Pickling and copying work as for any class with a ``__dict__``.

This module imports nothing beyond :mod:`operator` (already loaded by any Python start-up).
"""

from __future__ import annotations

from operator import attrgetter

TYPE_CHECKING = False  # not typing.TYPE_CHECKING: importing typing costs start-up time
if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any

__all__ = ["MISSING", "Field", "Record", "as_dict", "field"]


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()
"""No default given (as :data:`dataclasses.MISSING`)."""


class Field:
    """One field's options (the subset of :class:`dataclasses.Field` the package uses)."""

    __slots__ = ("compare", "default", "default_factory", "hash", "init", "name", "repr", "type")

    def __init__(self, default: Any = MISSING, default_factory: Any = MISSING,
                 init: bool = True, repr: bool = True, compare: bool = True,
                 hash: bool | None = None) -> None:
        if default is not MISSING and default_factory is not MISSING:
            raise ValueError("cannot specify both default and default_factory")
        self.default = default
        self.default_factory = default_factory
        self.init = init
        self.repr = repr
        self.compare = compare
        self.hash = hash
        self.name = ""
        self.type: Any = None


def field(*, default: Any = MISSING, default_factory: Callable[[], Any] | Any = MISSING,
          init: bool = True, repr: bool = True, compare: bool = True,
          hash: bool | None = None) -> Any:
    """A field with options, as :func:`dataclasses.field` (``hash=None``: as ``compare``)."""
    return Field(default, default_factory, init, repr, compare, hash)


def as_dict(record: Any) -> dict[str, Any]:
    """Field name -> value, in field order (shallow: :func:`dataclasses.asdict` also copies
    nested containers and records; the same for fields of plain values)."""
    return {f.name: getattr(record, f.name) for f in record.__record_fields__}


def _frozen_error(message: str) -> Exception:
    from dataclasses import FrozenInstanceError  # only when someone tries to modify a record

    return FrozenInstanceError(message)


class _DataclassView:
    """``__dataclass_fields__``/``__dataclass_params__`` of one record class, made on first use.

    Builds the dataclass the record stands for (same fields, options and defaults) and stores
    its two attributes on the record class, replacing this descriptor.
    """

    def __init__(self, attribute: str) -> None:
        self.attribute = attribute

    def __get__(self, obj: Any, owner: type) -> Any:
        import dataclasses

        options: dict[str, bool] = owner.__record_options__  # type: ignore[attr-defined]
        namespace: dict[str, Any] = {"__annotations__": {}, "__module__": owner.__module__,
                                     "__qualname__": owner.__qualname__}
        for f in owner.__record_fields__:  # type: ignore[attr-defined]
            namespace["__annotations__"][f.name] = f.type
            namespace[f.name] = dataclasses.field(
                default=dataclasses.MISSING if f.default is MISSING else f.default,
                default_factory=(dataclasses.MISSING if f.default_factory is MISSING
                                 else f.default_factory),
                init=f.init, repr=f.repr, compare=f.compare, hash=f.hash)
        twin = dataclasses.dataclass(**options)(type(owner.__name__, (), namespace))
        owner.__dataclass_fields__ = twin.__dataclass_fields__  # type: ignore[attr-defined]
        owner.__dataclass_params__ = twin.__dataclass_params__  # type: ignore[attr-defined]
        return getattr(owner, self.attribute)


class Record:
    """Base of the package's value classes; see the module docstring.

    Class keywords: ``frozen`` (default False) and ``eq`` (default True), as for
    :func:`dataclasses.dataclass`.
    """

    __slots__ = ()
    __record_fields__: tuple[Field, ...] = ()

    def __init_subclass__(cls, *, frozen: bool = False, eq: bool = True, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        fields = {f.name: f for f in cls.__record_fields__}  # inherited ones first
        for name, annotation in cls.__dict__.get("__annotations__", {}).items():
            if str(annotation).startswith(("ClassVar", "typing.ClassVar")):
                continue
            value = cls.__dict__.get(name, MISSING)
            f = value if isinstance(value, Field) else Field(default=value)
            if isinstance(f.default, (list, dict, set)):
                raise ValueError(f"mutable default {type(f.default)} for field {name} is not "
                                 "allowed: use default_factory")
            if isinstance(value, Field):
                if f.default is MISSING:
                    delattr(cls, name)
                else:
                    setattr(cls, name, f.default)
            f.name, f.type = name, annotation
            fields[name] = f
        all_fields = tuple(fields.values())
        cls.__record_fields__ = all_fields
        cls.__record_options__ = {"frozen": frozen, "eq": eq}
        cls.__dataclass_fields__ = _DataclassView("__dataclass_fields__")
        cls.__dataclass_params__ = _DataclassView("__dataclass_params__")
        names = frozenset(fields)

        def set_new(name: str, value: Any) -> None:
            if name not in cls.__dict__:
                value.__qualname__ = f"{cls.__qualname__}.{name}"
                setattr(cls, name, value)

        if "__init__" not in cls.__dict__:
            cls.__init__ = _LazyInit(cls, all_fields, frozen)  # type: ignore[misc]
        shown = tuple(f.name for f in all_fields if f.repr)

        def __repr__(self: Any) -> str:
            inner = ", ".join(f"{name}={getattr(self, name)!r}" for name in shown)
            return f"{self.__class__.__qualname__}({inner})"

        set_new("__repr__", __repr__)
        if "__match_args__" not in cls.__dict__:
            cls.__match_args__ = tuple(f.name for f in all_fields if f.init)
        if eq:
            compared = _key([f.name for f in all_fields if f.compare])
            hashed = _key([f.name for f in all_fields
                           if (f.compare if f.hash is None else f.hash)])

            def __eq__(self: Any, other: Any) -> Any:
                if other.__class__ is self.__class__:
                    return compared(self) == compared(other)
                return NotImplemented

            explicit_hash = "__hash__" in cls.__dict__ and not (
                cls.__dict__["__hash__"] is None and "__eq__" in cls.__dict__)
            set_new("__eq__", __eq__)
            if not explicit_hash:
                if frozen:
                    def __hash__(self: Any) -> int:
                        return hash(hashed(self))

                    __hash__.__qualname__ = f"{cls.__qualname__}.__hash__"
                    cls.__hash__ = __hash__  # type: ignore[method-assign]
                else:
                    cls.__hash__ = None  # type: ignore[assignment]
        if frozen:
            if "__setattr__" in cls.__dict__ or "__delattr__" in cls.__dict__:
                raise TypeError(f"cannot overwrite __setattr__ or __delattr__ in frozen "
                                f"{cls.__name__}")

            def __setattr__(self: Any, name: str, value: Any) -> None:
                if type(self) is cls or name in names:
                    raise _frozen_error(f"cannot assign to field {name!r}")
                super(cls, self).__setattr__(name, value)

            def __delattr__(self: Any, name: str) -> None:
                if type(self) is cls or name in names:
                    raise _frozen_error(f"cannot delete field {name!r}")
                super(cls, self).__delattr__(name)

            set_new("__setattr__", __setattr__)
            set_new("__delattr__", __delattr__)


class _LazyInit:
    """A record class's ``__init__`` until it is first looked up (to make an instance, or by
    ``cls.__init__``, :func:`inspect.signature` ...): then :func:`_make_init` compiles it and
    the function replaces this descriptor on the class, so the look-up returns it and every
    later one finds it directly. Record classes a run never instantiates skip the compile,
    the one costly step of a record class (0.03-0.2 ms each).
    """

    __slots__ = ("cls", "fields", "frozen", "post_init")

    def __init__(self, cls: type, fields: tuple[Field, ...], frozen: bool) -> None:
        self.cls = cls
        self.fields = fields
        self.frozen = frozen
        self.post_init = hasattr(cls, "__post_init__")  # as at class creation

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        cls = self.cls
        init = cls.__dict__.get("__init__")
        if init is self:  # not compiled yet (another thread may have just done it)
            init = _make_init(cls, self.fields, self.frozen, self.post_init)
            init.__qualname__ = f"{cls.__qualname__}.__init__"
            cls.__init__ = init  # type: ignore[misc]
        return init if obj is None else init.__get__(obj, owner)


def _key(names: list[str]) -> Callable[[Any], tuple[Any, ...]]:
    """The tuple of the named attributes (what a dataclass compares and hashes)."""
    if len(names) >= 2:
        return attrgetter(*names)  # type: ignore[return-value]
    if names:
        one = attrgetter(names[0])
        return lambda obj: (one(obj),)
    return lambda obj: ()


def _is_data_descriptor(cls: type, name: str) -> bool:
    """Whether `name` resolves on `cls` (its MRO) to a data descriptor (one with ``__set__``)."""
    for klass in cls.__mro__:
        if name in klass.__dict__:
            return hasattr(type(klass.__dict__[name]), "__set__")
    return False


def _make_init(cls: type, fields: tuple[Field, ...], frozen: bool,
               post_init: bool) -> Callable[..., None]:
    """``__init__`` for the fields, compiled once (the only generated code of a record);
    `post_init`: it ends calling ``self.__post_init__()``."""
    env: dict[str, Any] = {"__builtins__": __builtins__, "_setattr": object.__setattr__,
                           "_FACTORY": MISSING}
    params = ["self"]
    body = []
    # frozen: one update of the instance dict (what object.__setattr__ does field by field when
    # no class in the MRO has a data descriptor of that name and instances have a __dict__),
    # about half the compile time of one _setattr call per field
    by_dict = frozen and "__slots__" not in cls.__dict__ and not any(
        _is_data_descriptor(cls, f.name) for f in fields)
    for f in fields:
        if by_dict:
            target = f"{f.name!r}: {{}},"
        else:
            target = f"_setattr(self, {f.name!r}, {{}})" if frozen else f"self.{f.name} = {{}}"
        if f.default_factory is not MISSING:
            env[f"_factory_{f.name}"] = f.default_factory
            if f.init:
                params.append(f"{f.name}=_FACTORY")
                value = f"_factory_{f.name}() if {f.name} is _FACTORY else {f.name}"
            else:
                value = f"_factory_{f.name}()"
        elif f.init:
            if f.default is not MISSING:
                env[f"_default_{f.name}"] = f.default
                params.append(f"{f.name}=_default_{f.name}")
            else:
                params.append(f.name)
            value = f.name
        elif f.default is not MISSING:
            env[f"_default_{f.name}"] = f.default
            value = f"_default_{f.name}"
        else:
            continue
        body.append("    " + target.format(value))
    if by_dict and body:
        body = ["    self.__dict__.update({", *body, "    })"]
    if post_init:
        body.append("    self.__post_init__()")
    source = f"def __init__({', '.join(params)}):\n" + ("\n".join(body) or "    pass") + "\n"
    exec(source, env)
    init = env["__init__"]
    init.__annotations__ = {f.name: f.type for f in fields if f.init} | {"return": None}
    return init  # type: ignore[no-any-return]
