"""Exception types shared across lancar-bench.

Every error a user can cause derives from :class:`LancarError`, so the CLI can print one
clear line for it and exit non-zero instead of a traceback.
"""

from __future__ import annotations


class LancarError(Exception):
    """Base class for every error lancar-bench reports to a user."""


class TerrainError(LancarError, ValueError):
    """A terrain property is unknown or outside its valid range.

    It is also a :class:`ValueError`, so Gymnasium-style callers that catch ``ValueError``
    from ``env.reset(options=...)`` keep working.
    """


class RobotSpecError(LancarError, ValueError):
    """A robot spec file is missing, malformed or inconsistent."""
