"""Reading input files with errors that name the file (TOML specs and configs)."""

from __future__ import annotations

import tomllib
from pathlib import Path

from aerotailor.errors import InputError


def read_toml(path: str | Path, what: str) -> dict:
    """The parsed TOML file ``path``; a missing file or bad TOML is an InputError naming ``what`` and it."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: {what} file not found")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML ({exc})") from None
