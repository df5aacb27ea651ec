"""Counting the operations of SCL calls: the program is generated without inlining or unrolling (one
generated statement per SCL statement, located by the line table), every executed SCL line is counted
while a call runs, and the counts are weighed with the static cost of each line (opcount.py)."""

from __future__ import annotations

import hashlib
import sys
from collections import Counter
from contextlib import contextmanager
from types import FrameType

from ..codegen import generate
from ..errors import SclError, combine
from ..program import Compiled, Program, _python_code, analyse, collect_files
from ..walk import walk_stmts
from .opcount import CLASSES, line_costs


class InstrumentedProgram:
    """A loaded program (`.program`, the usual API) whose calls can be counted: `with ip.counting(): ...`
    then `ip.last_counts` ({class: count} of what ran inside the `with`)."""

    def __init__(self, program: Program, filename: str, linemap: list, costs: dict, checked):
        self.program = program
        self.checked = checked     # the checker's CheckedProgram (AST, scopes) the costs were computed from
        self._filename = filename
        # generated line -> index of its SCL line, None where the line costs nothing
        keys = sorted({loc for loc in linemap if loc is not None and tuple(loc) in costs})
        index = {k: i for i, k in enumerate(keys)}
        self._line_index = [index.get(loc) if loc is not None else None for loc in linemap]
        self._keys = keys
        self._line_costs = [costs[tuple(k)] for k in keys]
        self._hits = [0] * len(keys)   # of the last (or running) counted block
        self.last_counts: Counter = Counter()
        self._blocks: dict | None = None   # (path, line) -> the block the line is in, made on first use

    @contextmanager
    def counting(self):
        """Count the SCL lines executed inside the block into `last_counts` (replaced on exit)."""
        hits = self._hits = [0] * len(self._line_costs)
        last: dict[FrameType, int]  # the line index each running frame counted last
        line_index, filename, last = self._line_index, self._filename, {}

        def local(frame, event, _arg):
            if event == "line":
                i = line_index[frame.f_lineno]
                if i is not None and last.get(frame) != i:
                    last[frame] = i
                    hits[i] += 1
            elif event == "return":
                last.pop(frame, None)
            return local

        def global_trace(frame, _event, _arg):
            return local if frame.f_code.co_filename == filename else None

        previous = sys.gettrace()
        sys.settrace(global_trace)
        try:
            yield self
        finally:
            sys.settrace(previous)
            self.last_counts = self._weigh(hits)

    def use_estimated_runtime(self, cpu: str) -> None:
        """Make RUNTIME read the estimated execution time [s] on `cpu` of what ran so far inside `counting()`:
        the same SCL that times itself on the PLC then reports the estimate."""
        from .timing import estimate_seconds

        self.program.set_runtime_clock(lambda: estimate_seconds(self._weigh(self._hits), cpu))

    def _weigh(self, hits: list[int]) -> Counter:
        out: Counter = Counter({c: 0 for c in CLASSES})
        for n, cost in zip(hits, self._line_costs):
            if n:
                for k, v in cost.items():
                    out[k] += n * v
        return out

    def line_hits(self) -> dict:
        """{(path, line): executions} of the last counted block, for finding where the operations are spent."""
        return {tuple(k): n for k, n in zip(self._keys, self._hits) if n}

    def block_seconds(self, cpu: str) -> dict[str, float]:
        """{SCL block: estimated time [s] on `cpu` of its own lines} of the last counted block, costliest first."""
        from .timing import estimate_seconds

        if self._blocks is None:   # a block's code is the lines from its first to its last statement
            spans = []
            for block in self.checked.code.values():
                lines = [s.loc.line for s in walk_stmts(block.body)]
                if lines:
                    spans.append((block.body[0].loc.path, min(lines), max(lines), block.name))
            self._blocks = {tuple(k): next((name for path, lo, hi, name in spans if path == k[0] and lo <= k[1] <= hi),
                                           "?") for k in self._keys}
        counts: dict[str, Counter] = {}
        for n, key, cost in zip(self._hits, self._keys, self._line_costs):
            if n:
                total = counts.setdefault(self._blocks[tuple(key)], Counter())
                for k, v in cost.items():
                    total[k] += n * v
        seconds = {name: estimate_seconds(c, cpu) for name, c in counts.items()}
        return dict(sorted(seconds.items(), key=lambda item: -item[1]))


_COMPILED: dict[str, tuple] = {}   # key of the inputs -> (Compiled, line costs, checked program)


def instrumented_program(*paths, temps: str = "kept") -> InstrumentedProgram:
    """Load `paths` (as load_program) generated for counting; raises SclError with every error. Each call
    gives a program of its own (global DBs, module-level temps); the generated code is made once per
    process for the same sources."""
    files = collect_files(paths)
    key = hashlib.sha256(temps.encode())
    for f in files:
        key.update(str(f).encode() + b"\0" + f.read_bytes() + b"\0")
    digest = key.hexdigest()
    if digest not in _COMPILED:
        checked, errors = analyse(files)
        if errors:
            raise combine(errors)
        try:
            source, linemap = generate(checked, temps, plain=True)
        except RecursionError:
            raise SclError("the program is nested too deeply to translate (split long expressions)") from None
        compiled = Compiled(source, linemap, checked.blocks, checked.udts, checked.dbs, checked.constants)
        compiled.filename = f"<scl-cost-{digest[:16]}>"
        compiled.code = _python_code(compiled)
        _COMPILED[digest] = (compiled, line_costs(checked), checked)
    compiled, costs, checked = _COMPILED[digest]
    return InstrumentedProgram(Program(compiled), compiled.filename, compiled.linemap, costs, checked)
