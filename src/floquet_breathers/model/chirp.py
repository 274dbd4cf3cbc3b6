"""The phase of a chirped (linearly swept) additive drive.

A chirp ``(omega_start, omega_end, rate, t_start, back)`` sweeps the drive frequency
linearly from ``omega_start`` to ``omega_end`` at ``|d omega / dt| = rate``, starting at
``t_start``; with ``back = 1`` it sweeps back to ``omega_start`` at the same rate (an up
and down sweep, which shows the hysteresis of a response curve).  Then the frequency stays
constant.  With ``tau = t - t_start``, ``s = sign(omega_end - omega_start)`` and the sweep
time ``T_1 = |omega_end - omega_start| / rate``:

.. math::

    \\omega(t) = \\begin{cases}
        \\omega_s & \\tau \\le 0 \\\\
        \\omega_s + s r \\tau & 0 < \\tau \\le T_1 \\\\
        \\omega_e - s r (\\tau - T_1) & T_1 < \\tau \\le 2 T_1 \\text{ (back)} \\\\
        \\omega_e \\text{ or } \\omega_s \\text{ (back)} & \\text{after}
    \\end{cases}

and the drive is ``A_n cos(theta(t) + psi_n)`` with the exact phase integral
``theta(t) = omega_s t + integral_{t_start}^t (omega - omega_s)``: before the sweep the
drive is the unchirped ``cos(omega_s t + psi_n)``, and the phase is continuous with a
continuous derivative ``omega(t)``.  :func:`chirp_phase` is plain scalar arithmetic so the
compiled kernels inline the same function (``integrators.kernels``).
"""

from __future__ import annotations

#: Number of entries of a chirp tuple.
CHIRP_FIELDS = ("omega_start", "omega_end", "rate", "t_start", "back")


def chirp_phase(t: float, omega_start: float, omega_end: float, rate: float, t_start: float,
                back: float) -> tuple[float, float]:
    """``(theta(t), omega(t))`` of the chirp (module docstring); scalar, compilable."""
    tau = t - t_start
    base = omega_start * t
    if tau <= 0.0:
        return base, omega_start
    span = omega_end - omega_start
    s_rate = rate if span > 0.0 else -rate
    sweep = abs(span) / rate
    if tau <= sweep:
        return base + 0.5 * s_rate * tau * tau, omega_start + s_rate * tau
    up = 0.5 * s_rate * sweep * sweep  # phase gained over omega_s t during the sweep
    if back == 0.0:
        return base + up + span * (tau - sweep), omega_end
    sigma = tau - sweep
    if sigma <= sweep:
        return base + up + span * sigma - 0.5 * s_rate * sigma * sigma, omega_end - s_rate * sigma
    return base + span * sweep, omega_start


def sweep_duration(omega_start: float, omega_end: float, rate: float, back: float) -> float:
    """Time the chirp takes from ``t_start`` until its frequency is constant again."""
    return abs(omega_end - omega_start) / rate * (2.0 if back else 1.0)
