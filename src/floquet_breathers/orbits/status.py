"""Solver status: what happened, and what to try when it failed."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class SolverStatus:
    """Outcome of a periodic-orbit solver.

    Attributes
    ----------
    converged : bool
        The residual reached the requested tolerance (or its round-off floor, see
        ``reason``).
    reason : str
        What happened, in words (``"residual 3e-14 <= tol 1e-13"``, ``"diverged"`` ...).
    advice : tuple of str
        What to try next when it failed (empty when converged and unflagged); warnings
        about the problem (wb inside a phonon band ...) are listed as well.
    """

    converged: bool
    reason: str
    advice: tuple[str, ...] = field(default_factory=tuple)

    def __bool__(self) -> bool:
        return self.converged

    def to_dict(self) -> dict[str, Any]:
        return {"converged": self.converged, "reason": self.reason, "advice": list(self.advice)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> SolverStatus:
        return cls(bool(data["converged"]), str(data["reason"]),
                   tuple(str(a) for a in data.get("advice", ())))

    def __str__(self) -> str:
        head = ("converged" if self.converged else "NOT converged") + f": {self.reason}"
        return head + "".join(f"\n  - {a}" for a in self.advice)
