"""Depth profiles of the fluid resting on the bed: a film hanging above the current is left out, the
current itself is the solver's smoothed depth."""

from __future__ import annotations

import numpy as np

from conftest import CASES
from wcmps_post import profiles
from wcmps_post.io import KIND_FLUID, KIND_GATE_WALL, read_case

L0 = 0.02
ROWS, COLS = 5, 40


def _layer(jitter=0.0, seed=1):
    """A layer of ROWS x COLS fluid particles on the bed (x from 0, y from l0/2), jittered by up to
    `jitter` l0 in x and y."""
    i, j = np.meshgrid(np.arange(COLS), np.arange(ROWS), indexing="ij")
    x, y = (i.ravel() + 0.5) * L0, (j.ravel() + 0.5) * L0
    if jitter:
        r = np.random.default_rng(seed)
        x = x + r.uniform(-jitter, jitter, x.shape) * L0
        y = y + r.uniform(-jitter, jitter, y.shape) * L0
    return x, y


def _with_gate_film(film_bottom):
    """The layer, a gate wall (x = 0.41 m, y from 0.30 m up) and a one-particle film on its upstream
    face at x = 0.40 m from film_bottom to 0.44 m."""
    x, y = _layer()
    fy = np.arange(film_bottom, 0.44 + 1e-9, L0)
    gy = np.arange(0.30, 0.60, L0)
    xs = np.r_[x, np.full(len(fy), 0.40), np.full(len(gy), 0.41)]
    ys = np.r_[y, fy, gy]
    kind = np.r_[np.full(len(x) + len(fy), KIND_FLUID), np.full(len(gy), KIND_GATE_WALL)]
    return xs, ys, kind, len(fy)


def test_a_film_hanging_on_the_gate_is_not_depth_over_the_bed():
    x, y, kind, n_film = _with_gate_film(0.30)
    xc = np.arange(0.1, 0.7, L0)  # inside the layer (at least 2 l0 from its ends)
    inner = xc < (COLS - 2) * L0
    d = profiles.bed_profile(x, y, kind, L0, xc)
    assert d["left_out"] == n_film and d["on_gate"] == n_film
    np.testing.assert_allclose(d["left_out_area"], n_film * L0 * L0)
    np.testing.assert_allclose(d["h"][inner], ROWS * L0, atol=1e-12)  # no spike at the gate
    assert d["y_out"].min() >= 0.30 - 1e-12
    # Counting every fluid particle of a column (the solver's profile) puts the film in as depth.
    every = profiles.smoothed_depth(x[kind == KIND_FLUID], L0, xc)
    assert every.max() > ROWS * L0 + 0.1


def test_a_film_joined_to_the_current_counts():
    # The syrup dragged up by a gate that is still lifting: the film reaches down to the layer.
    x, y, kind, n_film = _with_gate_film(ROWS * L0 + 0.5 * L0)
    d = profiles.bed_profile(x, y, kind, L0, np.arange(0.1, 0.7, L0))
    assert d["left_out"] == 0


def test_a_disordered_current_is_kept_whole():
    for seed in range(5):
        x, y = _layer(jitter=0.3, seed=seed)
        assert profiles.on_bed(x, y, L0).all()


def test_a_drop_above_the_current_is_left_out_even_without_a_gate():
    x, y = _layer()
    x, y = np.r_[x, 0.3], np.r_[y, ROWS * L0 + 2 * L0]
    d = profiles.bed_profile(x, y, np.zeros(len(x), int), L0, [0.3])
    assert d["left_out"] == 1 and d["on_gate"] == 0


def test_where_nothing_hangs_it_is_the_solvers_profile(smoke):
    compared = 0
    for slope, gate, _ in CASES:
        c = read_case(smoke / f"slope{slope}-{gate}")
        for t in (t for t in c.profiles if t > 0):
            r = profiles.case_bed_profile(c, t)
            assert r is not None, f"no snapshot at the profile time {t} s of {c.name}"
            x, d = r
            if d["left_out"]:
                continue
            np.testing.assert_allclose(d["h"], c.profiles[t][1], rtol=1e-5, atol=1e-7)
            compared += 1
    assert compared >= 2
