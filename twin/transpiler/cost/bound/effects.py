"""What a call may write through a structured in-out parameter: the member paths under it a block (or the
blocks it passes the parameter on to) assigns, so that a caller forgets only those."""

from __future__ import annotations

from ... import ast as A
from ...walk import exprs_of, walk_expr, walk_stmts
from .domain import path_key, root_key


class Effects:
    """`written(block, param)`: the member paths under in-out `param` (lower names) that a call of `block`
    may write, relative to the parameter ("" for the whole of it)."""

    def __init__(self, checked):
        self.checked = checked
        self._memo: dict[tuple[str, str], frozenset] = {}

    def written(self, block: str, param: str) -> frozenset:
        key = (block, param)
        if key in self._memo:
            return self._memo[key]
        self._memo[key] = frozenset({""})   # a cycle of calls: the whole parameter
        code = self.checked.code.get(block)
        if code is None:
            return self._memo[key]
        out: set[str] = set()
        for path in self.paths(code.body):
            out |= _under(path, param)
        self._memo[key] = frozenset(out)
        return self._memo[key]

    def paths(self, stmts: list) -> set[str]:
        """The access paths statements (nested ones included) may write: assignment targets (the variable for
        a write through an index), FOR variables, call outputs, what callees write through in-outs."""
        out: set = set()
        for s in walk_stmts(stmts):
            if isinstance(s, A.Assign):
                out.add(_lvalue_path(s.target))
            elif isinstance(s, A.For):
                out.add(_lvalue_path(s.var))
            for top in exprs_of(s):
                for x in walk_expr(top):
                    if isinstance(x, A.Call) and x.target is not None and x.target.kind in ("fc", "fb"):
                        out |= self.call_paths(x)
        out.discard(None)
        return out

    def call_paths(self, call: A.Call) -> set:
        """The access paths a call may write (its outputs, what it writes through its in-outs, an FB instance)."""
        out = set()
        info = call.target.info
        for p in info.params:
            arg = call.target.args.get(p.name.lower())
            if arg is None or p.section == "VAR_INPUT":
                continue
            base = _lvalue_path(arg.value)
            if base is None or p.section == "VAR_OUTPUT" or path_key(arg.value) is None:
                out.add(base)
                continue
            out |= {f"{base}.{rel}" if rel else base for rel in self.written(info.name.lower(), p.name.lower())}
        if call.target.kind == "fb":
            out.add(_lvalue_path(call.target.instance))
        return out


def _lvalue_path(e) -> str | None:
    """The path a write to lvalue e may change (through an index: the whole array's path)."""
    while isinstance(e, (A.Index, A.Slice)):
        e = e.base
    return root_key(e)


def _under(path: str | None, param: str) -> set[str]:
    """{path relative to param} when `path` lies in `param` ("" for param itself), else {}."""
    if path is None:
        return set()
    if path == param:
        return {""}
    if path.startswith(param + "."):
        return {path[len(param) + 1:]}
    return set()
