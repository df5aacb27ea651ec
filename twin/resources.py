"""Where the shipped files are: the SCL sources, the MJCF models and the scenarios (the Foxglove
layout is made for each log: `twin.logging.layout`, `ruckig-twin layout`).

They ship inside the package (`twin/data/*`, links to the top-level folders in a checkout), so the
same paths work in a checkout, an editable install and an installed wheel.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def _data(name: str) -> Path:
    return Path(str(resources.files("twin") / "data" / name))


def scl_dir() -> Path:
    """The `RuckigOtg` SCL sources (`scl/`)."""
    return _data("scl")


def scl_sources(directory: Path | None = None) -> tuple[Path, ...]:
    """The product sources of the OTG: the files directly in `scl/` (not `scl/bench/`, `scl/examples/`), or
    directly in `directory` (another copy of them)."""
    return tuple(f for f in sorted((directory or scl_dir()).iterdir())
                 if f.is_file() and f.suffix.lower() in (".scl", ".udt", ".db", ".csv"))


def models_dir() -> Path:
    return _data("models")


def scenarios_dir() -> Path:
    return _data("scenarios")
