"""Depth profiles of the fluid that rests on the bed, from the VTK snapshots.

The solver's profiles (profiles/h_t*.csv, src/run/output/profiles.rs) spread the area of every
fluid particle of a column along the bed: syrup hanging on the raised gate, far above the current,
counts there as depth over the bed. Here a particle counts only when it rests on the bed: a chain
of fluid particles, each at most GAP l0 from the next, joins it to the bed (to a particle at most
GAP l0 above it). A column-wise test (the fluid from the bed up to the first bed-normal gap over
1.5 l0 in bins three l0 wide) was tried first: at l0 = 0.02 m it cut the pool itself beside the
gate, where the bins are half empty and consecutive particles of a column can be 1.8 l0 apart in y.
The depth is then the solver's smoothed depth (src/analysis/front.rs: h(x) = Σ l0 B((x − x_i)/l0),
B the cubic B-spline of support ±2 l0) of the particles that rest on the bed, so where none is left
out it is the solver's profile (within 5e-8 m, the CSV's rounding, on every profile of a 0°/6°
campaign at l0 = 0.02 m; tests/test_profiles.py checks it on the smoke campaign).
"""

from __future__ import annotations

import numpy as np

from .io import KIND_FLUID, KIND_GATE_WALL, read_snapshot

#: Fluid particles at most GAP l0 apart are joined; a particle at most GAP l0 above the bed touches it.
GAP = 1.5
#: A fluid particle left out within NEAR_GATE l0 of a gate wall particle is said to be on the gate.
NEAR_GATE = 2.0


def bspline(q):
    """The cubic B-spline of support ±2 with unit integral (src/analysis/front.rs `bspline`)."""
    q = np.abs(np.asarray(q, dtype=float))
    return np.where(q < 1.0, 2.0 / 3.0 - q * q + 0.5 * q**3, np.where(q < 2.0, (2.0 - q) ** 3 / 6.0, 0.0))


def smoothed_depth(xs, l0: float, xc):
    """h(x) = Σ l0 B((x − x_i)/l0) of particles at xs (m), at the points xc (m)."""
    xs = np.sort(np.asarray(xs, dtype=float))
    xc = np.asarray(xc, dtype=float)
    h = np.zeros_like(xc)
    for k, x in enumerate(xc):
        lo, hi = np.searchsorted(xs, [x - 2.0 * l0, x + 2.0 * l0])
        h[k] = l0 * bspline((x - xs[lo:hi]) / l0).sum()
    return h


def _pairs(x, y, r: float):
    """(i, j): every pair of the points (x, y) at most r apart (each pair once or twice, no i == j),
    from cells of side r."""
    n = len(x)
    cx, cy = np.floor(x / r).astype(np.int64), np.floor(y / r).astype(np.int64)
    cy = cy - cy.min() + 1
    span = int(cy.max()) + 2
    key = cx * span + cy
    order = np.argsort(key, kind="stable")
    ks = key[order]
    ii, jj = [], []
    for dx, dy in ((0, 0), (1, -1), (1, 0), (1, 1), (0, 1)):
        nk = (cx + dx) * span + (cy + dy)
        lo, hi = np.searchsorted(ks, nk, "left"), np.searchsorted(ks, nk, "right")
        cnt = hi - lo
        tot = int(cnt.sum())
        if not tot:
            continue
        i = np.repeat(np.arange(n), cnt)
        j = order[np.repeat(lo, cnt) + np.arange(tot) - np.repeat(np.cumsum(cnt) - cnt, cnt)]
        m = (i != j) & ((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 <= r * r)
        ii.append(i[m])
        jj.append(j[m])
    if not ii:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    return np.concatenate(ii), np.concatenate(jj)


def on_bed(x, y, l0: float, gap: float = GAP):
    """Which of the fluid particles at (x, y) (bed frame, m; y = 0 on the bed) rest on the bed: those
    joined to the bed by a chain of fluid particles, each at most `gap` l0 from the next, that
    starts within `gap` l0 of the bed."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = len(x)
    if not n:
        return np.zeros(0, dtype=bool)
    i, j = _pairs(x, y, gap * l0)
    # Connected components by the smallest index: minimum over the pairs, then pointer jumping.
    lab = np.arange(n)
    while True:
        new = lab.copy()
        np.minimum.at(new, i, lab[j])
        np.minimum.at(new, j, lab[i])
        new = new[new]
        if np.array_equal(new, lab):
            break
        lab = new
    seeded = np.unique(lab[y <= gap * l0])
    return np.isin(lab, seeded)


def bed_profile(x, y, kind, l0: float, xc, gap: float = GAP) -> dict:
    """The depth at xc (m) of the fluid resting on the bed (:func:`on_bed`), with what was left
    out: {'h', 'left_out' (count), 'left_out_area' (m²), 'fluid' (count), 'x_out', 'y_out',
    'on_gate' (how many of those left out are within NEAR_GATE l0 of a gate wall particle)}."""
    kind = np.asarray(kind)
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    f = kind == KIND_FLUID
    xf, yf = x[f], y[f]
    keep = on_bed(xf, yf, l0, gap)
    xo, yo = xf[~keep], yf[~keep]
    g = kind == KIND_GATE_WALL
    on_gate = 0
    if len(xo) and g.any():
        d2 = (xo[:, None] - x[g][None, :]) ** 2 + (yo[:, None] - y[g][None, :]) ** 2
        on_gate = int((d2.min(axis=1) <= (NEAR_GATE * l0) ** 2).sum())
    return {
        "h": smoothed_depth(xf[keep], l0, xc),
        "left_out": int((~keep).sum()),
        "left_out_area": float((~keep).sum()) * l0 * l0,
        "fluid": int(len(xf)),
        "x_out": xo,
        "y_out": yo,
        "on_gate": on_gate,
    }


def snapshot_at(case, t: float, tol: float = 1e-6):
    """The case's snapshot at time t (s), or None when none is within tol."""
    for s in case.snapshots:
        if abs(s.t - t) <= tol:
            return s
    return None


def case_bed_profile(case, t: float):
    """The solver's profile points at t with the depth of the fluid resting on the bed, from the
    snapshot at t: (x, bed_profile dict), or None without a snapshot at that time."""
    snap = snapshot_at(case, t)
    if snap is None or t not in case.profiles:
        return None
    x, _ = case.profiles[t]
    d = read_snapshot(snap.path)
    return x, bed_profile(d["x"], d["y"], d["kind"], case.spacing, x)


def depth_at(case, t: float) -> tuple:
    """(x, h, how) of the case at its profile time t: the depth of the fluid resting on the bed from
    the snapshot at t, else the solver's profile (every fluid particle of a column). `how` is a
    dict: 'bed' (True when from the bed-resting fluid) and, with it, bed_profile's account of what
    was left out."""
    r = case_bed_profile(case, t)
    if r is None:
        x, h = case.profiles[t]
        return x, h, {"bed": False}
    x, d = r
    return x, d["h"], dict(d, bed=True)


#: How the convergence figures' depths are counted, for their captions.
COUNTED = ("The depths count the fluid resting on the bed where a VTK snapshot falls on the profile time (as in "
           "the depth-profile section); without one they are the solver's profiles, which count every fluid "
           "particle of a column, syrup hanging on a raised gate included.")
