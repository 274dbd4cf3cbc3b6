"""The one participation and energy centre, and the layers' names that use them."""

from __future__ import annotations

import numpy as np
import pytest

from floquet_breathers.model.observables import energy_centre, participation
from floquet_breathers.orbits import identity, moving
from floquet_breathers.stability.localization import participation_numbers, site_weights
from floquet_breathers.thermal.observables import ThermalDataError
from floquet_breathers.thermal.observables import energy_centre as thermal_centre
from floquet_breathers.thermal.observables import participation as thermal_participation


def test_participation_counts_the_sites_that_carry_the_weight():
    rng = np.random.default_rng(3)
    w = np.zeros((4, 9))
    w[0, 5] = 2.0
    w[1, :] = 0.3
    w[2, [1, 2, 3]] = 1.0
    w[3] = rng.exponential(size=9)
    p = participation(w)
    assert p[:3] == pytest.approx([1.0, 9.0, 3.0])
    assert 1.0 < p[3] < 9.0
    # scale-free, and along any axis
    assert participation(7.0 * w) == pytest.approx(p, rel=1e-14)
    assert participation(w.T, axis=0) == pytest.approx(p, rel=1e-14)
    assert participation(np.zeros(5)) == 0.0


def test_the_layers_participations_are_the_one_formula():
    rng = np.random.default_rng(4)
    a = rng.normal(size=12)
    assert identity.participation(a) == pytest.approx(float(participation(a**2)), rel=1e-14)
    assert np.isnan(identity.participation(np.zeros(3)))
    vectors = rng.normal(size=(16, 3)) + 1j * rng.normal(size=(16, 3))
    w = site_weights(vectors, 8)
    # normalized weights: (sum w)^2 / sum w^2 = 1 / sum w^2
    assert participation_numbers(w) == pytest.approx(1.0 / np.sum(w**2, axis=0), rel=1e-13)
    e = rng.exponential(size=(5, 10))
    assert np.array_equal(moving.participation(e), participation(e))
    assert np.array_equal(thermal_participation(e), participation(e))
    with pytest.raises(ThermalDataError):
        thermal_participation(np.zeros(4))


def test_energy_centre_on_the_ring_crosses_the_seam_and_unwraps():
    n = 10
    sites = np.arange(n)
    # a localized bump moving by +0.5 sites per sample, through the seam
    centres = 7.0 + 0.5 * np.arange(12)
    e = np.exp(-0.5 * ((sites[None, :] - centres[:, None] + n / 2) % n - n / 2) ** 2)
    wrapped = energy_centre(e)
    assert np.all((wrapped >= 0) & (wrapped < n))
    assert wrapped == pytest.approx(np.mod(centres, n), abs=1e-9)
    track = energy_centre(e, unwrap=True)
    assert track == pytest.approx(centres, abs=1e-9)
    assert moving.energy_centre(e) == pytest.approx(centres, abs=1e-9)
    assert np.array_equal(thermal_centre(e), wrapped)


def test_energy_centre_on_an_open_chain_is_the_weighted_mean():
    e = np.array([[0.0, 1.0, 2.0, 1.0, 0.0], [0.0] * 5])
    centre = energy_centre(e, periodic=False)
    assert centre[0] == pytest.approx(2.0)
    assert np.isnan(centre[1])
    with pytest.raises(ThermalDataError):
        thermal_centre(e, periodic=False)
