"""Static bounds of the passes of FOR and WHILE loops (docs/otg.md, "Bounded-cost mode", "Proven bound").

Every rule is sound under the premises stated with it:
- interval: FOR v := a TO b BY k with intervals of a and b: at most (b.hi - a.lo) // k + 1 passes (k < 0 alike).
- counter: WHILE ... AND v > c AND ... (>=, <, <= alike, either side) where every pass that goes on changes
  the integer v by a constant of one sign (`v := v - 1`; a path that leaves the loop by EXIT or RETURN need
  not) and c is not written in the loop: from v's interval at the entry, at most v.hi - c.lo passes for
  `v > c` (one more for `v >= c`).
- array: an index expression `v` or `v ± constant` of an array dimension lo..hi is evaluated in every pass
  (the loop condition, or a statement of the body before any EXIT, CONTINUE or RETURN and before v is
  written) and v takes a new value in every pass (the FOR variable; a WHILE counter as above): at most
  hi - lo + 1 passes, because an index outside the declared bounds is a run-time error on the S7-1500
  (the programming-error OB, else STOP) and in the transpiler — the bound holds for every run without that
  error.
- geometric: WHILE over a comparison with an LREAL v (or v times a positive constant) where every pass
  multiplies v by a constant f > 0, f <> 1 (before any EXIT, CONTINUE or RETURN), nothing else writes it, and
  v grows (f > 1) on the small side of the comparison (`v * 2.0 <= rest`) or shrinks on the large side
  (`v >= cycleTime`): a positive finite LREAL spans less than 2^2099 : 1, so after ceil(2099 / |log2 f|) passes
  v is +infinity or 0 and the comparison with a finite value (> 0 for a shrinking v) is false. Premise: the
  other side is finite (> 0 for a shrinking v) and the start value positive and finite (the called block's
  documented preconditions).
"""

from __future__ import annotations

import math

from ... import ast as A
from ... import types as T
from ...analysis import written_roots
from ...walk import walk_expr, walk_stmts
from .domain import Itv, path_key

EXPONENT_SPAN = 2099   # log2 of the ratio of the largest finite LREAL to the smallest positive one, rounded up


def interval_passes(start, end, step: int) -> int | None:
    if not (isinstance(start, Itv) and isinstance(end, Itv)) or step == 0:
        return None
    if step > 0:
        return max(0, (end.hi - start.lo) // step + 1)
    return max(0, (start.hi - end.lo) // -step + 1)


def _ends_pass(s: A.Stmt) -> bool:
    return any(isinstance(x, (A.Exit, A.Continue, A.Return)) for x in walk_stmts([s]))


def _first_exprs(s: A.Stmt) -> list:
    """The expressions statement s evaluates whenever it runs, before any nested statement."""
    if isinstance(s, A.Assign):
        return [s.value, s.target]
    if isinstance(s, A.CallStmt):
        return [s.call]
    if isinstance(s, A.If):
        return [s.branches[0][0]]
    if isinstance(s, A.Case):
        return [s.selector]
    if isinstance(s, A.For):
        return [x for x in (s.start, s.end, s.step) if x is not None]
    if isinstance(s, A.While):
        return [s.cond]
    return []


def every_pass_exprs(cond: A.Expr | None, body: list, key: str) -> list:
    """Expressions evaluated in every pass of a loop, while `key` still holds the value of the pass start."""
    out = [cond] if cond is not None else []
    root = key.split(".")[0]
    for s in flat(body):
        if root in written_roots([s]):   # what the statement evaluates before it writes
            out.extend([s.value] if isinstance(s, A.Assign) else [] if isinstance(s, A.CallStmt)
                       else _first_exprs(s))
            break
        out.extend(_first_exprs(s))   # (not its nested statements: an IF's branches, a loop's body)
        if _ends_pass(s):
            break
    return out


def flat(body: list) -> list:
    """The statements of a body with its REGIONs opened (a region runs its statements in line)."""
    out = []
    for s in body:
        out.extend(flat(s.body) if isinstance(s, A.Region) else [s])
    return out


def _offset(e: A.Expr, key: str) -> int | None:
    """c when e is `key` (+ or - c, c a constant integer), else None."""
    while isinstance(e, A.Convert):
        e = e.operand
    if path_key(e) == key:
        return 0
    if isinstance(e, A.Binary) and e.op in ("+", "-") and path_key(_strip(e.left)) == key \
            and isinstance(e.right.const, int):
        return e.right.const if e.op == "+" else -e.right.const
    return None


def _strip(e):
    while isinstance(e, A.Convert):
        e = e.operand
    return e


def array_passes(exprs: list, key: str) -> int | None:
    """The least dimension size of an array indexed by key (+ c) in `exprs`, else None."""
    best = None
    for top in exprs:
        for x in walk_expr(top):
            if not isinstance(x, A.Index) or not isinstance(x.base.ty, T.ArrayType):
                continue
            for i, index in zip(x.base.ty.dims, x.indices):
                if _offset(index, key) is not None:
                    size = i[1] - i[0] + 1
                    best = size if best is None else min(best, size)
    return best


class _Unknown(Exception):
    pass


def pass_delta(body: list, key: str, exits: bool = False) -> Itv | None:
    """The interval of what one pass that goes on (falls through or CONTINUEs; with `exits` also one that
    leaves by EXIT or RETURN) adds to the integer `key`; None when some pass writes it otherwise than by
    adding a constant, or when no such pass exists."""
    try:
        fall, conts = _delta(body, key, Itv(0, 0), exits)
    except _Unknown:
        return None
    ends = [d for d in [fall, *conts] if d is not None]
    if not ends:
        return None
    return Itv(min(d.lo for d in ends), max(d.hi for d in ends))


def _delta(stmts: list, key: str, acc: Itv, exits: bool):
    conts: list = []
    root = key.split(".")[0]
    for s in stmts:
        if isinstance(s, A.Assign) and path_key(s.target) == key:
            step = _offset(s.value, key)
            if step is None:
                raise _Unknown
            acc = Itv(acc.lo + step, acc.hi + step)
        elif isinstance(s, (A.If, A.Case)):
            bodies = [b for _, b in s.branches] + [s.orelse or []]
            falls = []
            for b in bodies:
                fall, c = _delta(b, key, acc, exits)
                conts.extend(c)
                if fall is not None:
                    falls.append(fall)
            if not falls:
                return None, conts
            acc = Itv(min(f.lo for f in falls), max(f.hi for f in falls))
        elif isinstance(s, A.Region):
            fall, c = _delta(s.body, key, acc, exits)
            conts.extend(c)
            if fall is None:
                return None, conts
            acc = fall
        elif isinstance(s, (A.Exit, A.Return)):
            return None, conts + [acc] if exits else conts
        elif isinstance(s, A.Continue):
            return None, conts + [acc]
        elif root in written_roots([s]):
            raise _Unknown
    return acc, conts


def counter_passes(cond: A.Expr, body: list, value_at_entry, invariant) -> int | None:
    """The counter rule over the conjuncts of `cond`; value_at_entry(e) is e's value where the loop starts,
    invariant(e) whether the loop writes nothing e reads."""
    best = None
    for c in _conjuncts(cond):
        if not isinstance(c, A.Binary) or c.op not in ("<", "<=", ">", ">="):
            continue
        for var, bound, op in ((c.left, c.right, c.op), (c.right, c.left, _mirror(c.op))):
            key = path_key(_strip(var))
            if key is None or not T.is_int(_strip(var).ty) or not invariant(bound):
                continue
            delta, v0, lim = pass_delta(body, key), value_at_entry(_strip(var)), value_at_entry(bound)
            if delta is None or not isinstance(v0, Itv) or not isinstance(lim, Itv):
                continue
            if op in (">", ">=") and delta.hi <= -1:
                n = v0.hi - lim.lo + (op == ">=")
            elif op in ("<", "<=") and delta.lo >= 1:
                n = lim.hi - v0.lo + (op == "<=")
            else:
                continue
            n = max(0, n)
            best = n if best is None else min(best, n)
    return best


def induction(body: list, key: str, start, passes: int):
    """(the interval of `key` in any pass, after the loop) for an integer `key` the body only steps by
    constants, starting in interval `start` (one pass changes it by at most its pass delta); else None."""
    d = pass_delta(body, key, exits=True)
    if d is None or not isinstance(start, Itv):
        return None

    def after(k: int) -> Itv:
        return Itv(start.lo + min(0, k * d.lo), start.hi + max(0, k * d.hi))

    return after(max(0, passes - 1)), after(passes)


def monotone(body: list, key: str) -> bool:
    d = pass_delta(body, key)
    return d is not None and (d.hi <= -1 or d.lo >= 1)


def while_array_passes(cond: A.Expr, body: list) -> int | None:
    best = None
    keys = {path_key(_strip(x)) for x in walk_expr(cond) if isinstance(x, A.Index)
            for x in x.indices} | _indexed_keys(body)
    for key in sorted(k for k in keys if k is not None):
        if not monotone(body, key):
            continue
        n = array_passes(every_pass_exprs(cond, body, key), key)
        if n is not None:
            best = n if best is None else min(best, n)
    return best


def _indexed_keys(body: list) -> set:
    out = set()
    for s in flat(body):
        for top in _first_exprs(s):
            for x in walk_expr(top):
                if isinstance(x, A.Index):
                    for i in x.indices:
                        i = _strip(i)
                        out.add(path_key(_strip(i.left)) if isinstance(i, A.Binary) else path_key(i))
    return out


def geometric_passes(cond: A.Expr, body: list) -> int | None:
    """The geometric rule: v grows (factor > 1) on the small side of the comparison (v < x, v * k <= x) or
    shrinks (0 < factor < 1) on the large side (v >= x)."""
    for c in _conjuncts(cond):
        if not isinstance(c, A.Binary) or c.op not in ("<", "<=", ">", ">="):
            continue
        for side, small in ((c.left, c.op in ("<", "<=")), (c.right, c.op in (">", ">="))):
            side = _strip(side)
            if isinstance(side, A.Binary) and side.op == "*":
                k = side.right.const if side.right.const is not None else side.left.const
                if not isinstance(k, float) or k <= 0.0:
                    continue
                side = side.left if side.right.const is not None else side.right
            key = path_key(side)
            if key is None or not (isinstance(side.ty, T.ElemType) and side.ty.kind == "real"):
                continue
            factor = _scaling(body, key)
            if factor is not None and factor > 0.0 and (factor > 1.0) == small:
                return math.ceil(EXPONENT_SPAN / abs(math.log2(factor)))
    return None


def _scaling(body: list, key: str) -> float | None:
    """f when the body's only write of `key` is `key := key * f` in every pass, f a constant, |f| <> 1."""
    root = key.split(".")[0]
    writes = [s for s in walk_stmts(body) if root in written_roots([s]) and not isinstance(s, (A.If, A.Case,
                                                                                                 A.Region))]
    if len(writes) != 1:
        return None
    for s in flat(body):
        if s is writes[0]:
            v = s.value
            if isinstance(v, A.Binary) and v.op == "*" and path_key(_strip(v.left)) == key \
                    and isinstance(v.right.const, float) and v.right.const not in (0.0, 1.0, -1.0):
                return v.right.const
            return None
        if _ends_pass(s):
            return None
    return None


def _conjuncts(e: A.Expr) -> list:
    if isinstance(e, A.Binary) and e.op == "AND" and e.ty == T.BOOL:
        return _conjuncts(e.left) + _conjuncts(e.right)
    return [e]


def _mirror(op: str) -> str:
    return {"<": ">", "<=": ">=", ">": "<", ">=": "<="}[op]
