"""The transpiled SCL RuckigOtg behind the surface of `ruckig.Ruckig` (see docs/otg.md)."""

from twin.otg.params import SclInput, SclOutput
from twin.otg.scl_ruckig import STATUS, OutputParameter, SclRuckig, result_of_status

__all__ = ["OutputParameter", "SclInput", "SclOutput", "SclRuckig", "STATUS", "result_of_status"]
