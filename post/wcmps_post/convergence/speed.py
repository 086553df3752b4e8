"""Speed against error: the Pareto front of cost and error, and its figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..common import colours, finish, plt, style_axes

def pareto_mask(cost, err) -> np.ndarray:
    """True for the points no other point beats on both cost and error (lower is better on both; a
    point equal on one and better on the other dominates). NaNs are never on the front."""
    cost = np.asarray(cost, float)
    err = np.asarray(err, float)
    n = len(cost)
    ok = np.isfinite(cost) & np.isfinite(err)
    mask = np.zeros(n, bool)
    for i in range(n):
        if not ok[i]:
            continue
        dominated = ok & (cost <= cost[i]) & (err <= err[i]) & ((cost < cost[i]) | (err < err[i]))
        mask[i] = not dominated.any()
    return mask


def speed_error_figure(points, out: Path, name: str, title: str, err_label: str) -> Path:
    """Wall time (left) and particle-steps (right) against error, one point per spacing and gate
    method, the Pareto front joined and ringed. points: [{cost_wall, cost_ps, err, l0, gate, label}]."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    gates = sorted({p["gate"] for p in points})
    markers = dict(zip(gates, "osD^v<>"))
    l0s = sorted({p["l0"] for p in points}, reverse=True)
    cols = dict(zip(l0s, colours(len(l0s))))
    err = np.array([p["err"] for p in points], float)
    for ax, key, xl in ((axes[0], "cost_wall", "wall time to reach it, s"),
                        (axes[1], "cost_ps", "particle-steps to reach it")):
        cost = np.array([p[key] for p in points], float)
        for p, c, e in zip(points, cost, err):
            if np.isfinite(c) and np.isfinite(e) and c > 0 and e > 0:
                ax.loglog(c, e, markers[p["gate"]], color=cols[p["l0"]], ms=8)
        pm = pareto_mask(np.where(cost > 0, cost, np.nan), np.where(err > 0, err, np.nan))
        if pm.any():
            o = np.argsort(cost[pm])
            ax.loglog(cost[pm][o], err[pm][o], "-", color="crimson", lw=1.2, zorder=0, label="Pareto front")
            ax.loglog(cost[pm], err[pm], "o", ms=14, mfc="none", mec="crimson", mew=1.5)
        for p, c, e in zip(points, cost, err):
            if np.isfinite(c) and np.isfinite(e) and c > 0 and e > 0:
                ax.annotate(f"{p['l0']:g}", (c, e), textcoords="offset points", xytext=(6, 4), fontsize=7)
        style_axes(ax, xl, err_label, grid=0.25, which="both", legend=None)
    handles = [plt.Line2D([], [], marker=markers[g], ls="none", color="0.3", label=f"{g}") for g in gates]
    handles += [plt.Line2D([], [], marker="o", ls="none", color=cols[h], label=f"$l_0$ = {h:g} m") for h in l0s]
    handles += [plt.Line2D([], [], color="crimson", marker="o", mfc="none", label="Pareto front")]
    axes[1].legend(handles=handles, fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    return finish(fig, out / name)

