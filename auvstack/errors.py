"""Errors that the command-line tools turn into one line and exit code 2."""

from __future__ import annotations


class ConfigError(ValueError):
    """A bad file, key, value or argument. ``str(err)`` is the one line a user sees.

    The message names the file (when there is one) and the key or problem, e.g.
    ``vehicles/mola.yaml: key 'mass': must be a positive finite number``.
    """

    def __init__(self, message: str, source: str | None = None, key: str | None = None):
        self.source = source
        self.key = key
        parts = []
        if source:
            parts.append(str(source))
        if key:
            parts.append(f"key '{key}'")
        parts.append(message)
        super().__init__(": ".join(parts))
