"""System instructions called like FCs (an in-out parameter, a return value): RUNTIME.

RUNTIME (S7-1200/1500 "Measure program runtime"): `#t := RUNTIME(MEM := #mem);` returns the seconds since
the call that last wrote `#mem` and writes the current counter into `#mem`. The Python backend's module reads
the counter from `_CLOCK[0]()` (seconds; `time.perf_counter` unless `Program.set_runtime_clock` replaces it,
e.g. by the cost model's estimate); the C backend's from the function pointer `g->clock` (the host's
CLOCK_MONOTONIC, the clock of time.perf_counter, unless `CProgram.set_runtime_clock` puts a Python callable
behind it; cbackend/runtime_c.py).
"""

from __future__ import annotations

from . import types as T

SYSTEM_FCS = {
    "runtime": T.BlockInfo("FUNCTION", "RUNTIME", [T.Param("MEM", "VAR_IN_OUT", T.LREAL, "MEM")], T.LREAL,
                           pyname="_sys_runtime"),
}
