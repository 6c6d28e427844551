"""The optional libraries the exporters need, imported only when an export runs."""

from __future__ import annotations

import importlib
from types import ModuleType

from lfd_bench.exceptions import LfdBenchError


def require(module: str) -> ModuleType:
    """Import ``module`` or fail with one line saying how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise LfdBenchError(
            f"exporting needs {module.split('.')[0]}: pip install lfd-bench[export]"
        ) from None
