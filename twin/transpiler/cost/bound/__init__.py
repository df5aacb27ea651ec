"""A static upper bound of the operations of one SCL call, sound for every input (docs/otg.md, "Proven bound"):
an abstract interpreter over the checked AST (interpreter.py) with known values and integer intervals
(domain.py, evaluate.py) and loop bounds (loops.py); otg.py combines it for FB "RuckigOtg"."""

from .domain import Itv, Known
from .interpreter import BoundAnalysis, cmax

__all__ = ["BoundAnalysis", "Itv", "Known", "cmax"]
