"""MAV Risk Studio's engine from Python: fault analysis of multirotors, admissible sets, planners,
flights with rotor faults, fault campaigns and the layout search (docs/python.md).

Arrays come back as numpy arrays, summaries as the dicts of the CLI's JSON (``mavrisk COMMAND --json``).
"""

from ._mavrisk import (
    Airframe,
    CancelledError,
    Error,
    FileError,
    Project,
    Rotor,
    SolverError,
    ValidationError,
    __version__,
    analyze,
    campaign,
    hull,
    margins,
    plan,
    search,
    simulate,
)

__all__ = [
    "Airframe",
    "CancelledError",
    "Error",
    "FileError",
    "Project",
    "Rotor",
    "SolverError",
    "ValidationError",
    "__version__",
    "analyze",
    "campaign",
    "hull",
    "margins",
    "plan",
    "search",
    "simulate",
]
