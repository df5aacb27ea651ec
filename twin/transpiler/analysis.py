"""Analyses of the checked AST shared by the backends: the variables statements write or use, the blocks that
can call themselves, whether a block reads an FB instance through a global DB."""

from __future__ import annotations

from . import ast as A
from .walk import exprs_of, root_name, walk_expr, walk_stmts


def written_places(stmts):
    """Every operand statements may write: assignment targets, FOR counters, the arguments of call outputs and
    in-outs, FB instances (a structured input passed on as an input is not: the callee copies what it writes)."""
    for s in walk_stmts(stmts):
        if isinstance(s, A.Assign):
            yield s.target
        elif isinstance(s, A.For):
            yield s.var
        for top in exprs_of(s):
            for e in walk_expr(top):
                if isinstance(e, A.Call) and e.target is not None and e.target.kind in ("fc", "fb"):
                    for prm in e.target.info.params:
                        a = e.target.args.get(prm.name.lower())
                        if a is not None and prm.section != "VAR_INPUT":
                            yield a.value
                    if e.target.kind == "fb":
                        yield e.target.instance


def written_roots(stmts) -> set[str]:
    """Variables (lower-case) that statements may write (written_places)."""
    return {name for name in map(root_name, written_places(stmts)) if name is not None}


def used_roots(stmts) -> set[str]:
    out = set()
    for s in walk_stmts(stmts):
        for top in exprs_of(s):
            for e in walk_expr(top):
                if isinstance(e, A.Name):
                    out.add(root_name(e))
                elif isinstance(e, A.Call) and e.target is not None and e.target.kind == "fb":
                    out.add(root_name(e.target.instance))
    return {name for name in out if name is not None}


def accesses_globals(p) -> bool:
    """Whether any block reads or calls a global data block (then an FB instance may alias a global DB)."""
    for block in p.code.values():
        for s in walk_stmts(block.body):
            for top in exprs_of(s):
                for e in walk_expr(top):
                    if isinstance(e, A.Name) and isinstance(e.sym, tuple) and e.sym[0] == "db" \
                            and e.sym[1].type.fb is not None:
                        return True
    return False


def recursive_blocks(p) -> set[str]:
    """Generated names of the blocks that can reach themselves through calls."""
    calls: dict[str, set[str]] = {}
    for key, block in p.code.items():
        out = calls.setdefault(p.blocks[key].pyname, set())
        for s in walk_stmts(block.body):
            for top in exprs_of(s):
                for e in walk_expr(top):
                    if isinstance(e, A.Call) and e.target is not None and e.target.kind in ("fc", "fb"):
                        out.add(e.target.info.pyname)
    recursive = set()
    for start in calls:
        stack, seen = list(calls[start]), set()
        while stack:
            name = stack.pop()
            if name == start:
                recursive.add(start)
                break
            if name not in seen:
                seen.add(name)
                stack.extend(calls.get(name, ()))
    return recursive
