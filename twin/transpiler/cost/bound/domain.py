"""The abstract values of the cost bound: integer intervals and known constants, held per access path.

A value is an `Itv` (an integer interval, a constant when lo = hi), a `Known` constant of another type
(Bool, LReal; bit strings are integers), an `Excl` (an integer other than one value) or None (nothing known). An `Env` maps access paths
("input.ndofs", "stage") to values; a path not in it is unknown, or the range of its integer type.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from ... import ast as A
from ... import types as T


class Itv(NamedTuple):
    lo: int
    hi: int

    @property
    def const(self) -> int | None:
        return self.lo if self.lo == self.hi else None


class Known(NamedTuple):
    value: Any


class Excl(NamedTuple):
    """An integer known to differ from `value`."""

    value: int


def const_value(v):
    """The Python value of a known abstract value, else None."""
    if isinstance(v, Itv):
        return v.const
    if isinstance(v, Known):
        return v.value
    return None


def from_python(x):
    """The abstract value of a folded constant."""
    if isinstance(x, bool) or not isinstance(x, int):
        return Known(x)
    return Itv(x, x)


def type_range(t) -> Itv | None:
    """The interval of every value of an integer (or bit-string) type, else None."""
    if isinstance(t, T.ElemType) and t.kind in ("int", "bits") and t.bits:
        return Itv(t.min, t.max)
    return None


def hull(a, b):
    """The least value holding a and b (None when they are of different kinds or unknown)."""
    if isinstance(a, Itv) and isinstance(b, Itv):
        return Itv(min(a.lo, b.lo), max(a.hi, b.hi))
    return a if a == b else None


def path_key(e: A.Expr) -> str | None:
    """The access path of a local variable or a member chain of one ("input.ndofs"), else None."""
    parts = []
    while isinstance(e, A.Member):
        parts.append(e.name.lower())
        e = e.base
    if isinstance(e, A.Name) and e.sym is not None and not isinstance(e.sym, tuple):
        parts.append(e.sym.name.lower())
        return ".".join(reversed(parts))
    return None


def root_key(e: A.Expr) -> str | None:
    """The access path of the outermost member chain an lvalue lies in (the variable itself for an index)."""
    while isinstance(e, (A.Index, A.Slice)) or isinstance(e, A.Member) and path_key(e) is None:
        e = e.base
    while True:
        key = path_key(e)
        if key is not None:
            return key
        if not isinstance(e, (A.Member, A.Index, A.Slice)):
            return None
        e = e.base


class Env(dict):
    """Access path -> abstract value of one program point. Paths under the variables in `untracked` (parameters
    that may name the same variable as another parameter of the call) are never recorded."""

    untracked: frozenset = frozenset()

    def __setitem__(self, key: str, value) -> None:
        if key.split(".")[0] not in self.untracked:
            super().__setitem__(key, value)

    def update(self, other=(), **kw) -> None:   # type: ignore[override]
        for k, v in dict(other, **kw).items():
            self[k] = v

    def copy(self) -> Env:
        out = Env(self)
        out.untracked = self.untracked
        return out

    def kill(self, key: str) -> None:
        """Forget what is known of `key` and of every path under it."""
        prefix = key + "."
        for k in [k for k in self if k == key or k.startswith(prefix)]:
            del self[k]

    def kill_lvalue(self, e: A.Expr) -> None:
        """Forget what a write to the lvalue `e` may change (a write through an index: the whole variable)."""
        while isinstance(e, (A.Index, A.Slice)):
            e = e.base
        key = root_key(e)
        if key is not None:
            self.kill(key)

    def copy_under(self, src: str, dst: str) -> None:
        """What is known under path `src` is known under `dst` (a structured assignment)."""
        prefix = src + "."
        for k, v in list(self.items()):
            if k.startswith(prefix):
                self[dst + k[len(src):]] = v

    def known_under(self, src: str, dst: str) -> dict:
        """{path under `dst`: value} of what is known under `src` (a structured argument)."""
        prefix = src + "."
        return {dst + k[len(src):]: v for k, v in self.items() if k.startswith(prefix)}


def join(a: Env | None, b: Env | None) -> Env | None:
    """The environment holding at a point both a and b reach (None: a point no path reaches)."""
    if a is None:
        return b
    if b is None:
        return a
    out = Env()
    out.untracked = a.untracked | b.untracked
    for k, v in a.items():
        if k in b:
            h = hull(v, b[k])
            if h is not None:
                out[k] = h
    return out
