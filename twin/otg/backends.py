"""One interface for both OTG backends: the `ruckig` package and the transpiled SCL RuckigOtg.

"scl" runs the transpiled SCL on the transpiler's Python backend, "scl-c" on its C backend (the same results
bit for bit; without a C compiler it says so on stderr and runs the Python backend).
`make_otg(name, dofs, cycle_time)` returns an `Otg`: an object with `ruckig.Ruckig`'s
`update(input, output) -> ruckig.Result` surface, the input it reads (a `ruckig.InputParameter`; for the SCL
backends the FB's own `SclInput`, whose fields live in the FB) and the output object it writes
(`new_position` … `new_jerk`, `time`, `new_calculation`, `pass_to_input`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import ruckig

from twin.otg.contract import OtgInput

BACKENDS = ("scl", "scl-c", "ruckig")

try:
    from twin.transpiler.errors import SclRuntimeError

    _SCL_RUNTIME_ERRORS: tuple[type[Exception], ...] = (SclRuntimeError,)
except ImportError:
    _SCL_RUNTIME_ERRORS = ()


class OtgUnavailable(RuntimeError):
    """The requested backend cannot be constructed here (message says why)."""


@dataclass
class Otg:
    """An `OtgBackend` (twin.otg.contract) around `ruckig.Ruckig` or `SclRuckig`."""

    name: str
    otg: Any
    input: OtgInput
    output: Any

    last_error: str = ""
    own_stop: bool = False  # the output after an error is the backend's own stop (the SCL FB's)

    @property
    def supports_state_tolerance(self) -> bool:
        """Whether the backend has the FB's `currentStateTolerance` (issue 4)."""
        return hasattr(self.otg, "current_state_tolerance")

    def set_state_tolerance(self, tolerance: float) -> None:
        self.otg.current_state_tolerance = tolerance

    def estimated_call_seconds(self, cpu: str) -> float:
        return self.otg.last_call_seconds(cpu)

    def update(self) -> int:
        """One OTG call; returns the `ruckig.Result` value, outputs unchanged on failure. The
        `ruckig` package raises on invalid input (reported as `ErrorInvalidInput`); a run-time error
        in the SCL (as a PLC would stop on) is reported as `Error` with its location in `last_error`."""
        try:
            return int(self.otg.update(self.input, self.output))
        except ruckig.RuckigError as exc:
            self.last_error = str(exc).strip()
            return int(ruckig.Result.ErrorInvalidInput)
        except ValueError as exc:  # a result the binding's enum lacks: -101, ErrorTrajectoryDuration
            code = str(exc).split(" ", 1)[0]
            if not code.lstrip("-").isdigit():
                raise
            self.last_error = "trajectory duration beyond Ruckig's limit of 7.6e3 s" if code == "-101" else str(exc)
            return int(code)
        except _SCL_RUNTIME_ERRORS as exc:
            self.last_error = str(exc)
            return int(ruckig.Result.Error)

    @property
    def stops_on_error(self) -> bool:
        """Whether the output after an error is the backend's own error reaction (the SCL FB brakes
        to a jerk-limited stop); the `ruckig` package leaves the last output unchanged instead."""
        return self.own_stop

    def status(self, result: int) -> int:
        """The SCL status word, or the result itself for the `ruckig` backend."""
        return int(self.output.status) if self.own_stop else result


def make_otg(name: str, dofs: int, cycle_time: float, instrument: bool = False, stages_per_cycle: int = 0) -> Otg:
    """`instrument`: count the SCL FB's operations per call (for `estimated_call_seconds`); `stages_per_cycle`
    > 0: the FB's bounded-cost mode (docs/otg.md)."""
    if stages_per_cycle and name == "ruckig":
        raise OtgUnavailable("otg.stages_per_cycle is the bounded-cost mode of the SCL FB; the 'ruckig' backend "
                             "has none: use the scl or scl-c backend")
    if instrument and name != "scl":
        raise OtgUnavailable(f"plc.cpu estimates the execution time of the SCL FB from its counted operations; "
                             f"the {name!r} backend has none to count: run it with --otg scl")
    if name == "ruckig":
        return Otg(name, ruckig.Ruckig(dofs, cycle_time), ruckig.InputParameter(dofs), ruckig.OutputParameter(dofs))
    if name in ("scl", "scl-c"):
        try:
            from twin.otg import SclRuckig

            otg = SclRuckig(dofs, cycle_time, instrument=instrument, backend="c" if name == "scl-c" else "python",
                            stages_per_cycle=stages_per_cycle)
        except Exception as exc:  # missing module, or SCL sources that do not load
            raise OtgUnavailable(f"the SCL OTG backend is not available: {type(exc).__name__}: {exc}") from None
        return Otg(name, otg, otg.input, otg.output, own_stop=True)
    raise OtgUnavailable(f"unknown OTG backend {name!r} (choose from {', '.join(BACKENDS)})")
