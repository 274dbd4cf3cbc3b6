"""The Krein-coloured multiplier plots and the breather panels draw what they claim."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from test_stability_floquet import WB, in_phase_orbit, single_site_amplitude

from floquet_breathers.model import LatticeParams, hamiltonian
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.plotting.breather import plot_breather_panels
from floquet_breathers.plotting.floquet import (
    KREIN_STYLE,
    plot_multiplier_evolution,
    plot_multipliers,
)
from floquet_breathers.stability import floquet_spectrum


@pytest.fixture(scope="module")
def breather():
    params = LatticeParams(N=8, Omega=2 * WB)
    period, n_steps = 2 * np.pi / WB, 128
    guess = np.zeros(params.N)
    guess[3] = single_site_amplitude(params.with_(N=3, kappa=0.0), period)
    u0 = in_phase_orbit(params, period, guess, n_steps)
    orbit = SimpleNamespace(params=params, u0=u0, p0=np.zeros(params.N), period=period, wb=WB,
                            n_steps=n_steps)
    spectrum = floquet_spectrum(params, u0, orbit.p0, 0.0, period, n_steps=n_steps,
                                extended=True)
    return orbit, spectrum


def collections_by_gid(ax):
    return {c.get_gid(): c for c in ax.collections if c.get_gid()}


def test_multiplier_plot_markers_follow_krein_signs(breather, tmp_path):
    _, spectrum = breather
    fig = plot_multipliers(spectrum)
    ax = fig.axes[0]
    drawn = collections_by_gid(ax)
    for sign in (1, -1, 0):
        mask = spectrum.krein == sign
        if not np.any(mask):
            assert f"krein{sign:+d}" not in drawn
            continue
        points = drawn[f"krein{sign:+d}"].get_offsets()
        np.testing.assert_allclose(np.sort_complex(points[:, 0] + 1j * points[:, 1]),
                                   np.sort_complex(spectrum.multipliers[mask]))
        colour = drawn[f"krein{sign:+d}"].get_edgecolor()[0]
        assert np.allclose(colour[:3], __import__("matplotlib").colors.to_rgb(
            KREIN_STYLE[sign]["color"]))
    # the extended system's +1 pair is black (signature 0)
    assert "krein+0" in drawn
    fig.savefig(tmp_path / "multipliers.png")
    assert (tmp_path / "multipliers.png").stat().st_size > 1000


def test_evolution_plot_has_every_multiplier_of_every_spectrum():
    zero = np.zeros(4)
    values = [1.3, 1.6, 2.0]  # away from Omega = 2 w_q / n except n = 1, q = 0 at 2.0
    spectra = [floquet_spectrum(linear_lattice(N=4, kappa=0.1, delta=0.1, Omega=om), zero, zero,
                                0.0, 2 * np.pi / om, n_steps=100) for om in values]
    fig = plot_multiplier_evolution(spectra, values, xlabel=r"$\Omega$")
    ax_mod, ax_arg = fig.axes
    points = np.concatenate([c.get_offsets() for c in ax_mod.collections])
    assert points.shape[0] == sum(s.multipliers.size for s in spectra)
    expected = np.concatenate([np.abs(s.multipliers) for s in spectra])
    np.testing.assert_allclose(np.sort(points[:, 1]), np.sort(expected))
    # Omega = 2 sits in the first Mathieu tongue: a modulus above 1 appears only there
    assert set(points[points[:, 1] > 1 + 1e-6, 0].tolist()) == {2.0}
    with pytest.raises(ValueError, match="spectra"):
        plot_multiplier_evolution(spectra, values[:2])


def test_breather_panels_show_orbit_and_conserved_energy_over_period(breather, tmp_path):
    orbit, spectrum = breather
    fig = plot_breather_panels(orbit, spectrum, neighbours=1)
    profile, _, eigen, coords, energy = fig.axes
    # the profile stems are u_n(0)
    stem_y = profile.containers[0].markerline.get_ydata()
    np.testing.assert_allclose(stem_y, orbit.u0)
    # coordinates of centre 3 and its neighbours start at u0 and return to it after T
    lines = {line.get_gid(): line for line in coords.get_lines()}
    assert set(lines) == {"site2", "site3", "site4"}
    for site in (2, 3, 4):
        y = lines[f"site{site}"].get_ydata()
        assert y[0] == pytest.approx(orbit.u0[site], abs=1e-14)
        assert y[-1] == pytest.approx(orbit.u0[site], abs=1e-9)
    # H(T) = H(0) for an exact breather (the modulation repeats after T)
    h = next(line for line in energy.get_lines() if line.get_gid() == "energy").get_ydata()
    assert h[0] == pytest.approx(float(hamiltonian(orbit.params, orbit.u0, orbit.p0, 0.0)))
    assert abs(h[-1] - h[0]) < 1e-9
    # the eigenvector panel shows the localized mode, heaviest at the centre
    bars = np.array([patch.get_height() for patch in eigen.patches[:orbit.params.N]])
    assert int(np.argmax(np.abs(bars))) == 3
    fig.savefig(tmp_path / "panels.png")
    assert (tmp_path / "panels.png").stat().st_size > 1000
