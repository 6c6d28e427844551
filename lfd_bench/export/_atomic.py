"""Write a file or a folder under a temporary name beside it, then rename it into place."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from lfd_bench.exceptions import InvalidArgumentError


def check_free(out: Path) -> None:
    """Refuse an ``out`` that holds anything: an export never overwrites data."""
    if out.is_dir():
        if any(out.iterdir()):
            raise InvalidArgumentError(f"--out {out} exists and is not empty; choose another")
    elif out.exists() or out.is_symlink():
        raise InvalidArgumentError(f"--out {out} exists; choose another (nothing is overwritten)")


@contextmanager
def atomic_path(out: Path, directory: bool) -> Iterator[Path]:
    """Yield a temporary path beside ``out`` to write; on success it is renamed to ``out``
    (an empty folder at ``out`` is replaced), on failure it is removed."""
    check_free(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if directory:
        tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp"))
    else:
        fd, name = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp")
        os.close(fd)
        tmp = Path(name)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, (0o777 if directory else 0o666) & ~umask)  # not mkstemp's private 0600
    try:
        yield tmp
        check_free(out)  # nothing appeared there meanwhile
        if out.is_dir():
            out.rmdir()
        os.replace(tmp, out)
    except BaseException:
        if tmp.is_dir():
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.unlink(missing_ok=True)
        raise
