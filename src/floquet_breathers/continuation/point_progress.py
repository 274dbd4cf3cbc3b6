"""Continuation points counted in a :class:`~floquet_breathers.progress.Progress`.

:func:`point_progress` turns a progress task into the engine's per-point hook
(:data:`~floquet_breathers.continuation.engine.PointHook`): every new point of the branch
advances the task by one and, with ``notes``, prints one line (value, Newton updates,
residual, stability).
"""

from __future__ import annotations

from floquet_breathers.continuation.branch import Branch
from floquet_breathers.continuation.engine import PointHook
from floquet_breathers.progress import Progress, as_progress


def point_progress(progress: Progress | bool | None, known: Branch | None = None,
                   notes: bool = False) -> PointHook:
    """The hook counting the points of a branch not in ``known`` (a resumed branch's
    points are not counted again), with one note per point when ``notes``."""
    bar = as_progress(progress)
    seen: set[float] = set() if known is None else {p.value for p in known.points}

    def hook(branch: Branch) -> None:
        for p in branch.points:
            if p.value in seen:
                continue
            seen.add(p.value)
            bar.advance(1)
            if notes:
                verdict = (f"{p.stability}, max |lambda| = {p.max_abs:.8g}" if p.stability
                           else "")
                bar.note(f"  {branch.parameter} = {p.value:.8g}: {p.iterations} Newton "
                         f"updates, residual {p.residual:.1e}  {verdict}")

    return hook


__all__ = ["point_progress"]
