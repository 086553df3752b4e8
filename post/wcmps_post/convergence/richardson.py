"""Richardson extrapolation and Roache's grid-convergence index from three spacings."""

from __future__ import annotations

import math

#: Roache's safety factor for the GCI with three or more grids.
FS = 1.25


def richardson(h, f, fs: float = FS, max_iter: int = 200) -> dict:
    """Observed order, extrapolated value and GCI from three solutions f at spacings h (any order).

    The procedure of Celik et al. (2008, J. Fluids Eng. 130, 078001), after Roache (1994): with
    h1 < h2 < h3, e21 = f2 − f1, e32 = f3 − f2, r21 = h2/h1, r32 = h3/h2, the order p solves
    p = |ln|e32/e21| + q(p)| / ln r21, q(p) = ln((r21^p − s)/(r32^p − s)), s = sign(e32/e21) (solved by
    bisection; q = 0 for a constant ratio). The convergence ratio R = e21/e32 classifies the triple:

    * ``monotone``: 0 < R < 1; p, the extrapolated f_ext = (r21^p f1 − f2)/(r21^p − 1) and
      GCI_fine = Fs |(f1 − f2)/f1| / (r21^p − 1) are given.
    * ``oscillatory``: R < 0; no order is claimed (p, f_ext NaN); the uncertainty is bounded by half the
      range of the three values (``band``), GCI = Fs × band / |f1|.
    * ``divergent``: R ≥ 1 (differences grow with refinement); nothing is extrapolated.
    * ``converged``: the two finest agree to rounding (e21 ≈ 0); f_ext = f1, GCI 0.
    * ``invalid``: a missing or non-finite value.

    Returns {status, p, f_ext, gci, R, h, f, band, asymptotic} (asymptotic: GCI32 / (r21^p GCI21),
    ≈ 1 in the asymptotic range; NaN when not monotone)."""
    hf = sorted(zip((float(v) for v in h), (float(v) for v in f)))
    nan = float("nan")
    out = {"status": "invalid", "p": nan, "f_ext": nan, "gci": nan, "R": nan, "band": nan, "asymptotic": nan,
           "h": [a for a, _ in hf], "f": [b for _, b in hf]}
    if len(hf) != 3 or not all(math.isfinite(a) and a > 0 and math.isfinite(b) for a, b in hf):
        return out
    (h1, f1), (h2, f2), (h3, f3) = hf
    if not (h1 < h2 < h3):
        return out
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    scale = max(abs(f1), abs(f2), abs(f3), 1e-300)
    out["band"] = 0.5 * (max(f1, f2, f3) - min(f1, f2, f3))
    if abs(e21) <= 1e-12 * scale:
        out.update(status="converged", f_ext=f1, gci=0.0, R=0.0)
        return out
    if abs(e32) <= 1e-12 * scale:
        out.update(status="divergent", R=math.inf)
        return out
    R = e21 / e32
    out["R"] = R
    if R < 0:
        out.update(status="oscillatory", gci=fs * out["band"] / max(abs(f1), 1e-300))
        return out
    if R >= 1:
        out["status"] = "divergent"
        return out
    # Monotone: e32/e21 = r21^p (r32^p − 1)/(r21^p − 1) for f = f_ext + C h^p (Celik's equation with
    # s = 1), solved by bisection, which unlike the fixed-point iteration also converges when r32 >> r21.
    target = math.log(e32 / e21)

    def F(p):
        return p * math.log(r21) + math.log(math.expm1(p * math.log(r32)) / math.expm1(p * math.log(r21))) - target

    lo, hi = 1e-6, 50.0
    if F(lo) >= 0:  # the differences shrink too slowly for any positive order
        out["status"] = "divergent"
        return out
    if F(hi) <= 0:
        hi = 200.0
        if F(hi) <= 0:
            out["status"] = "invalid"
            return out
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        if F(mid) < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * max(1.0, hi):
            break
    p = 0.5 * (lo + hi)
    rp = r21**p
    f_ext = (rp * f1 - f2) / (rp - 1)
    gci21 = fs * abs(e21 / f1) / (rp - 1)
    gci32 = fs * abs(e32 / f2) / (r32**p - 1)
    out.update(status="monotone", p=p, f_ext=f_ext, gci=gci21, asymptotic=gci32 / (rp * gci21))
    return out


def describe(rr: dict) -> str:
    """A plain-words reading of a :func:`richardson` result, for tables and notes."""
    st = rr["status"]
    if st == "monotone":
        extra = ""
        if rr["p"] > 6 or rr["p"] < 0.3:
            extra = " (order outside 0.3–6: the spacings are probably not in the asymptotic range; treat with care)"
        return f"monotone, p = {rr['p']:.2f}{extra}"
    if st == "oscillatory":
        return (f"oscillatory (R = {rr['R']:.2f}): no order is claimed; uncertainty ± half the range, "
                f"{rr['band']:.3g}")
    if st == "divergent":
        return "not converging (the differences grow as l0 falls): nothing extrapolated"
    if st == "converged":
        return "the two finest agree: converged to output precision"
    return "not enough finite values (a run ends before this time, or fewer than three spacings)"
