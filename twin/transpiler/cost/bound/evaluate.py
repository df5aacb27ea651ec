"""Abstract evaluation of checked expressions: what is known of a value at analysis time (domain.py).

Integers are intervals (wrapping at the type's range makes a result unknown), other values known constants.
Member reads of a global DB that no block writes are its start values ("RuckigConst" enumerations); member
reads of a UDT field named in the premises (e.g. every "typeRuckigInput".nDofs = n) take the premise's value.
"""

from __future__ import annotations

import operator

from ... import ast as A
from ... import types as T
from .domain import Env, Excl, Itv, Known, from_python, path_key, type_range

_COMPARE = {"=": operator.eq, "<>": operator.ne, "<": operator.lt, "<=": operator.le, ">": operator.gt,
            ">=": operator.ge}


def _tdiv(a: int, b: int) -> int:
    """Integer division truncating toward zero (S7)."""
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b > 0) else -q


def _fit(v, t):
    """v, or None when it leaves the range of the integer type t (the operation wraps)."""
    r = type_range(t)
    if isinstance(v, Itv) and r is not None and (v.lo < r.lo or v.hi > r.hi):
        return None
    return v


def _bool(v):
    return v.value if isinstance(v, Known) and isinstance(v.value, bool) else None


def _compare(op: str, a, b):
    if isinstance(b, Excl):
        a, b, op = b, a, {"<": ">", "<=": ">=", ">": "<", ">=": "<="}.get(op, op)
    if isinstance(a, Excl):
        if isinstance(b, Itv) and b.const == a.value and op in ("=", "<>"):
            return Known(op == "<>")
        return None
    if isinstance(a, Itv) and isinstance(b, Itv):
        if a.const is not None and b.const is not None:
            return Known(_COMPARE[op](a.lo, b.lo))
        if op in ("<", ">="):
            decided = True if a.hi < b.lo else False if a.lo >= b.hi else None
        elif op in (">", "<="):
            decided = True if a.lo > b.hi else False if a.hi <= b.lo else None
        else:
            decided = False if a.hi < b.lo or a.lo > b.hi else None
        if decided is None:
            return None
        return Known(decided if op in ("<", ">", "=") else not decided)
    if isinstance(a, Known) and isinstance(b, Known):
        try:
            return Known(bool(_COMPARE[op](a.value, b.value)))
        except TypeError:
            return None
    return None


class Evaluator:
    """`value(e, env)`: the abstract value of expression `e` where `env` holds."""

    def __init__(self, checked, premises: dict[tuple[str, str], object], call_value=None):
        self.premises = premises   # (lower UDT name, lower member) -> abstract value
        self.call_value = call_value   # (call, env) -> the value an FC call returns, or None
        written = _written_dbs(checked)
        self.const_dbs = {key for key in checked.dbs if key not in written}

    def value(self, e: A.Expr, env: Env):
        if e.const is not None and not isinstance(e, A.Call):
            return from_python(e.const)
        method = getattr(self, "_" + type(e).__name__, None)
        return method(e, env) if method is not None else None

    def _Name(self, e: A.Name, env: Env):
        key = path_key(e)
        return env.get(key) if key is not None else None

    def _Member(self, e: A.Member, env: Env):
        key = path_key(e)
        if key is not None and key in env:
            return env[key]
        base_ty = e.base.ty
        if isinstance(base_ty, T.StructType) and base_ty.name:
            premise = self.premises.get((base_ty.name.lower(), e.name.lower()))
            if premise is not None:
                return premise
        base = e.base
        if isinstance(base, A.Name) and isinstance(base.sym, tuple) and base.sym[0] == "db":
            info = base.sym[1]
            field = info.type.field(e.name) if isinstance(info.type, T.StructType) else None
            if info.name.lower() in self.const_dbs and field is not None and field.init is not None \
                    and T.is_elementary(field.type):
                return from_python(field.init)
        return None

    def _Convert(self, e: A.Convert, env: Env):
        v = self.value(e.operand, env)
        if isinstance(v, Itv) and type_range(e.ty) is not None:
            return _fit(v, e.ty)
        return None

    def _Unary(self, e: A.Unary, env: Env):
        v = self.value(e.operand, env)
        if e.op == "-" and isinstance(v, Itv):
            return _fit(Itv(-v.hi, -v.lo), e.ty)
        if e.op == "NOT" and _bool(v) is not None:
            return Known(not _bool(v))
        return None

    def _Binary(self, e: A.Binary, env: Env):
        a, b = self.value(e.left, env), self.value(e.right, env)
        op = e.op
        if op in _COMPARE:
            return _compare(op, a, b)
        if op in ("AND", "OR", "XOR") and e.ty == T.BOOL:
            x, y = _bool(a), _bool(b)
            if op == "AND" and (x is False or y is False):
                return Known(False)
            if op == "OR" and (x is True or y is True):
                return Known(True)
            if x is None or y is None:
                return None
            return Known({"AND": x and y, "OR": x or y, "XOR": x != y}[op])
        if not (isinstance(a, Itv) and isinstance(b, Itv)) or type_range(e.ty) is None:
            return None
        if op in ("+", "-", "*"):
            f = {"+": operator.add, "-": operator.sub, "*": operator.mul}[op]
            ends = [f(x, y) for x in (a.lo, a.hi) for y in ((b.hi, b.lo) if op == "-" else (b.lo, b.hi))]
            return _fit(Itv(min(ends), max(ends)), e.ty)
        d = b.const
        if d is None or d == 0:
            return None
        if op == "/":
            ends = [_tdiv(a.lo, d), _tdiv(a.hi, d)]
            return Itv(min(ends), max(ends))
        if op == "MOD" and d > 0:
            if a.lo >= 0 and a.hi - a.lo < d and a.lo % d <= a.hi % d:
                return Itv(a.lo % d, a.hi % d)
            if a.const is not None:
                r = a.lo - _tdiv(a.lo, d) * d   # the sign of the dividend (S7)
                return Itv(r, r)
            return Itv(-(d - 1) if a.lo < 0 else 0, d - 1 if a.hi > 0 else 0)
        return None

    def _Call(self, e: A.Call, env: Env):
        target = e.target
        if target is None:
            return None
        if target.kind == "fc":
            return self.call_value(e, env) if self.call_value is not None else None
        if target.kind != "builtin":
            return None
        name = str(target.info).upper()
        args = [self.value(x, env) for x in target.args] if isinstance(target.args, list) else []
        if name in ("MIN", "MAX") and args:
            los = [v.lo if isinstance(v, Itv) else None for v in args]
            his = [v.hi if isinstance(v, Itv) else None for v in args]
            r = type_range(e.ty)
            if r is None:
                return None
            known_los = [x for x in los if x is not None]
            known_his = [x for x in his if x is not None]
            if name == "MIN":   # at most the least known upper end; at least the least lower end if all known
                hi = min(known_his, default=r.hi)
                lo = min(known_los) if len(known_los) == len(los) else r.lo
            else:
                lo = max(known_los, default=r.lo)
                hi = max(known_his) if len(known_his) == len(his) else r.hi
            return Itv(lo, hi)
        return None


def _written_dbs(checked) -> set[str]:
    """Lower names of the global DBs some block writes (analysis.written_places)."""
    from ...analysis import written_places

    def db_of(x):
        while isinstance(x, (A.Member, A.Index, A.Slice)):
            x = x.base
        if isinstance(x, A.Name) and isinstance(x.sym, tuple) and x.sym[0] == "db":
            return x.sym[1].name.lower()
        return None

    return {name for block in checked.code.values() for name in map(db_of, written_places(block.body))
            if name is not None}
