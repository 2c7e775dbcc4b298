"""Strict YAML loading: unknown or missing keys, wrong shapes and non-finite numbers
become a :class:`ConfigError` naming the file and the key."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml

from auvstack.errors import ConfigError


def load_yaml(path: str | Path) -> dict:
    """Read a YAML mapping; a missing file or a malformed line is a one-line ConfigError."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError("file not found", source=str(p))
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise ConfigError(f"malformed YAML: {where}{problem}", source=str(p)) from err
    if not isinstance(data, dict):
        raise ConfigError("expected a mapping at the top level", source=str(p))
    return data


class Checker:
    """Walks a parsed YAML mapping, naming every key path in its errors."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, key: str, message: str):
        raise ConfigError(message, source=self.source, key=key)

    def keys(self, mapping: Any, key: str, required: set[str], optional: set[str] = frozenset()):
        if not isinstance(mapping, dict):
            self.fail(key or "<top>", "expected a mapping")
        unknown = sorted(set(mapping) - required - set(optional))
        if unknown:
            where = f"{key}.{unknown[0]}" if key else str(unknown[0])
            allowed = ", ".join(sorted(required | set(optional)))
            self.fail(where, f"unknown key (allowed: {allowed})")
        missing = sorted(required - set(mapping))
        if missing:
            where = f"{key}.{missing[0]}" if key else missing[0]
            self.fail(where, "missing")

    def number(self, value: Any, key: str, positive: bool = False, nonneg: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, f"expected a number, got {value!r}")
        v = float(value)
        if not np.isfinite(v):
            self.fail(key, f"must be finite, got {value!r}")
        if positive and v <= 0:
            self.fail(key, f"must be positive, got {value!r}")
        if nonneg and v < 0:
            self.fail(key, f"must be non-negative, got {value!r}")
        return v

    def integer(self, value: Any, key: str, minimum: int = 0) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            self.fail(key, f"must be an integer >= {minimum}, got {value!r}")
        return value

    def vector(self, value: Any, key: str, length: int, nonpos: bool = False,
               positive: bool = False) -> np.ndarray:
        if not isinstance(value, (list, tuple)) or len(value) != length:
            self.fail(key, f"expected a list of {length} numbers, got {value!r}")
        out = np.array([self.number(v, f"{key}[{i}]", positive=positive)
                        for i, v in enumerate(value)])
        if nonpos and np.any(out > 0):
            self.fail(key, "hydrodynamic derivatives must be <= 0 (Fossen's signs)")
        return out

    def boolean(self, value: Any, key: str) -> bool:
        if not isinstance(value, bool):
            self.fail(key, f"expected true or false, got {value!r}")
        return value

    def string(self, value: Any, key: str) -> str:
        if not isinstance(value, str) or not value:
            self.fail(key, f"expected a non-empty string, got {value!r}")
        return value

    def repo_file(self, value: Any, key: str, root: Path, what: str) -> Path:
        """``value`` names an existing file relative to ``root`` (the repository): the
        config stays portable between clones, and a typo fails at load, not an hour in."""
        if not isinstance(value, str) or not value or not (root / value).is_file():
            self.fail(key, f"must name {what} (relative to the repository root) that exists, "
                           f"got {value!r}")
        return root / value
