"""Narrowing what is known from a condition that holds: `constrain(ev, env, e, lo, hi)` makes the integer
expression e lie in [lo, hi] by narrowing the variables it is made of (a variable, ± or * a constant, MIN
and MAX of such), and tells whether that is possible at all (False: no run takes this path)."""

from __future__ import annotations

from ... import ast as A
from ... import types as T
from .domain import Env, Excl, Itv, path_key, type_range

UNBOUNDED = 1 << 62


def _strip(e):
    while isinstance(e, A.Convert):
        e = e.operand
    return e


def constrain(ev, env: Env, e: A.Expr, lo: int, hi: int) -> bool:
    v = ev.value(e, env)
    cur = v if isinstance(v, Itv) else type_range(e.ty)
    if cur is not None:
        lo, hi = max(lo, cur.lo), min(hi, cur.hi)
    if lo > hi:
        return False
    e = _strip(e)
    key = path_key(e)
    if key is not None:
        if T.is_int(e.ty) and -UNBOUNDED < lo and hi < UNBOUNDED:
            env[key] = Itv(lo, hi)
        return True
    if isinstance(e, A.Binary) and e.op in ("+", "-", "*"):
        left, right = ev.value(e.left, env), ev.value(e.right, env)
        if isinstance(right, Itv) and right.const is not None:
            c = right.const
            if e.op == "+":
                return constrain(ev, env, e.left, _sub(lo, c), _sub(hi, c))
            if e.op == "-":
                return constrain(ev, env, e.left, _sub(lo, -c), _sub(hi, -c))
            if c > 0:
                return constrain(ev, env, e.left, _ceil_div(lo, c), _floor_div(hi, c))
        elif isinstance(left, Itv) and left.const is not None:
            c = left.const
            if e.op == "+":
                return constrain(ev, env, e.right, _sub(lo, c), _sub(hi, c))
            if e.op == "-":   # c - x in [lo, hi]: x in [c - hi, c - lo]
                return constrain(ev, env, e.right, _sub(-hi, -c), _sub(-lo, -c))
            if c > 0:
                return constrain(ev, env, e.right, _ceil_div(lo, c), _floor_div(hi, c))
        return True
    if isinstance(e, A.Call) and e.target is not None and e.target.kind == "builtin" \
            and str(e.target.info).upper() in ("MIN", "MAX") and isinstance(e.target.args, list):
        args = e.target.args
        if str(e.target.info).upper() == "MIN":   # every argument >= lo, and one of them <= hi
            every, one = (lo, UNBOUNDED), (-UNBOUNDED, hi)
        else:                                     # every argument <= hi, and one of them >= lo
            every, one = (-UNBOUNDED, hi), (lo, UNBOUNDED)
        if not all(constrain(ev, env, a, *every) for a in args):
            return False
        able = [a for a in args if _can(ev, env, a, *one)]
        if not able:
            return False
        if len(able) == 1:
            return constrain(ev, env, able[0], *one)
    return True


def _can(ev, env: Env, e: A.Expr, lo: int, hi: int) -> bool:
    v = ev.value(e, env)
    return not isinstance(v, Itv) or (v.lo <= hi and lo <= v.hi)


def _sub(x: int, c: int) -> int:
    return x if abs(x) >= UNBOUNDED else x - c


def _ceil_div(x: int, c: int) -> int:
    return x if abs(x) >= UNBOUNDED else -(-x // c)


def _floor_div(x: int, c: int) -> int:
    return x if abs(x) >= UNBOUNDED else x // c


def constrain_compare(ev, env: Env, cond: A.Expr, truth: bool) -> bool:
    """Narrow env by an integer comparison with a known side holding (truth) or not; False: impossible."""
    if not isinstance(cond, A.Binary) or cond.op not in ("<", "<=", ">", ">=", "=", "<>"):
        return True
    op = cond.op if truth else {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "=": "<>", "<>": "="}[cond.op]
    left, right = ev.value(cond.left, env), ev.value(cond.right, env)
    if isinstance(right, Itv) and right.const is not None and T.is_int(_strip(cond.left).ty):
        side, c = cond.left, right.const
    elif isinstance(left, Itv) and left.const is not None and T.is_int(_strip(cond.right).ty):
        side, c = cond.right, left.const
        op = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "=", "<>": "<>"}[op]
    else:
        return True
    bounds = {"<": (-UNBOUNDED, c - 1), "<=": (-UNBOUNDED, c), ">": (c + 1, UNBOUNDED), ">=": (c, UNBOUNDED),
              "=": (c, c)}
    if op == "<>":
        v = ev.value(side, env)
        if isinstance(v, Itv):
            if v.const == c:
                return False
            if v.lo == c or v.hi == c:
                return constrain(ev, env, side, v.lo + (v.lo == c), v.hi - (v.hi == c))
            return True
        key = path_key(_strip(side))
        if key is not None and v is None:
            env[key] = Excl(c)
        return True
    return constrain(ev, env, side, *bounds[op])
