"""The hard-case checks of a campaign folder (each case ended as expected, finite, inside the walls
and none lost, fluid volume plus outflow within 2 %, outflow within the case's allowance, kinetic
energy at most what the fluid can release), from the one implementation:
`wcmps campaign DIR --check --json` (src/campaign/check/)."""

from __future__ import annotations

import html
import json
import subprocess
from pathlib import Path


def run_checks(wbin: Path, campaign_dir: Path) -> list:
    """The checks of every case, as the binary reports them (exit 0 all pass, 6 one fails)."""
    p = subprocess.run([str(wbin), "campaign", str(campaign_dir), "--check", "--json"],
                       capture_output=True, text=True, timeout=600)
    if p.returncode not in (0, 6):
        raise RuntimeError(f"wcmps campaign --check: exit {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)


def _num(v, fmt):
    return "—" if v is None else fmt.format(v)


def checks_html(checks: list) -> str:
    """An HTML table of the checks, one row per case, and a line of totals."""
    rows = []
    for c in checks:
        out = c["outcome"]
        if out == "done":
            outcome, diag = "done", ""
        elif "stopped" in out:
            outcome, diag = "stopped by a guard", out["stopped"]
        else:
            outcome, diag = "failed", out.get("failed", "")
        ke, kr = c.get("ke_max"), c.get("ke_ratio")
        ratio = f" ({100 * kr:.1f} %)" if ke is not None and kr is not None else ""
        exp = c.get("expect") or {}
        expect = exp.get("end", "finish")
        ov, of = c.get("outflow_volume"), c.get("outflow_fraction")
        outflow = ("—" if ov is None else f"{ov:.2e}"
                   + ("" if of is None else f" ({100 * of:.2f} %, allowed {100 * exp.get('max_outflow', 0.0):.2f} %)"))
        verdict = "pass" if c["pass"] else "FAIL: " + "; ".join(c["failures"])
        rows.append(
            f"<tr><td class=l>{html.escape(c['name'])}</td><td class=l>{expect}</td><td class=l>{outcome}</td>"
            f"<td>{_num(c.get('t_end'), '{:g}')}</td><td>{_num(c.get('t_last'), '{:g}')}</td>"
            f"<td>{'yes' if c['finite'] else 'NO'}</td><td>{c['outside']} / {c['lost']}</td>"
            f"<td>{_num(None if c.get('volume_dev') is None else 100 * c['volume_dev'], '{:.2f}')}</td>"
            f"<td>{outflow}</td><td>{_num(ke, '{:.3e}')}{ratio}</td><td class=l>{html.escape(verdict)}"
            + (f"<br><small>{html.escape(diag)}</small>" if diag else "") + "</td></tr>"
        )
    n_fail = sum(not c["pass"] for c in checks)
    n_stop = sum(c["pass"] and isinstance(c["outcome"], dict) and "stopped" in c["outcome"] for c in checks)
    return (
        "<h2>Checks</h2><p>From each case's series.csv and final checkpoint "
        "(<code>wcmps campaign DIR --check</code>): each case ends as it is expected to (<code>expect:</code> "
        "finish, or guard_stop: a guard's stop of a case expected to finish fails it); no non-finite value, "
        "no fluid particle outside the walls or lost (those that left over a wall's top are counted), fluid "
        "volume plus outflow within 2 % of the volume at t = 0, outflow within the case's "
        "<code>max_outflow</code>, kinetic energy at most the potential energy the fluid can release "
        "(E<sub>p</sub>(0) − E<sub>p</sub> of its lowest state in the container).</p>"
        "<table><tr><th class=l>case</th><th class=l>expect</th><th class=l>outcome</th><th>t_end s</th><th>t_last s</th>"
        "<th>finite</th><th>outside / lost</th><th>max |ΔV/V0| %</th><th>outflow m² (of V0)</th>"
        "<th>KE max J/m (of releasable)</th>"
        "<th class=l>verdict</th></tr>" + "".join(rows) + "</table>"
        f"<p>{len(checks)} case(s): {len(checks) - n_fail} passed ({n_stop} stopped by a guard, as expected), {n_fail} failed.</p>"
    )
