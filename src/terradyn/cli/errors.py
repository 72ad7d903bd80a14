"""The CLI's user error, at the bottom of :mod:`terradyn.cli` (commands raise
it, :mod:`terradyn.cli.main` prints it)."""

from __future__ import annotations

__all__ = ["CommandError"]


class CommandError(Exception):
    """A user error found by a command handler; printed as one line."""
