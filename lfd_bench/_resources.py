"""Where the shipped data lives: inside the wheel, or at the top of a source checkout.

A wheel carries ``assets/``, ``tasks/``, ``scripted_demos/`` and ``benchmarks/baselines/`` under
``lfd_bench/_data/`` (see ``pyproject.toml``); an editable install reads them from the repository.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_SOURCES = {"baselines": Path("benchmarks") / "baselines"}


@cache
def data_dir(name: str) -> Path:
    """The directory of shipped data ``name``: assets, tasks, scripted_demos or baselines."""
    packaged = _PACKAGE / "_data" / name
    if packaged.is_dir():
        return packaged
    return _PACKAGE.parent / _SOURCES.get(name, Path(name))
