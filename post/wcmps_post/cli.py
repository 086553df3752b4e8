"""`python -m wcmps_post report CAMPAIGN --out report`: the study's report from a campaign folder;
`python -m wcmps_post rest RUNS --out report/rest`: the still tank's rest state, thesis against extrapolated."""

from __future__ import annotations

import argparse
import sys

from .io import InputError


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="wcmps_post", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("report", help="build report/index.html and its figures from a campaign folder")
    r.add_argument("campaign", help="campaign folder (campaign.json + case folders), a folder of case folders, or one case folder")
    r.add_argument("--out", default="report", help="output folder (default report)")
    r.add_argument("--wcmps", default=None, help="the wcmps binary (default target/release/wcmps, $WCMPS_BIN, PATH)")
    r.add_argument("--no-render", action="store_true", help="skip the pyvista renders and GIFs")
    r.add_argument("--water", default=None,
                   help="a water dam-break campaign folder (several spacings) to compare with Martin & Moyce in the convergence section")
    r.add_argument("--max-frames", type=int, default=60, help="frames per GIF at most (default 60)")
    s = sub.add_parser("rest", help="run the still tanks (where missing) and build REPORT/rest.html: the rest state, "
                       "thesis against extrapolated")
    s.add_argument("runs", help="folder of the still-tank runs (made where missing)")
    s.add_argument("--out", default="report/rest", help="output folder (default report/rest)")
    s.add_argument("--wcmps", default=None, help="the wcmps binary (default target/release/wcmps, $WCMPS_BIN, PATH)")
    s.add_argument("--case", default=None, help="the still tank's case file (default cases/hydrostatic.yaml)")
    s.add_argument("--t-end", type=float, default=10.0, help="run.t_end of each run, s (default 10)")
    s.add_argument("--times", default="0,1,10", help="times of the pressure profiles, s (default 0,1,10)")
    s.add_argument("--snapshot-every", type=float, default=0.5, help="output.snapshot_every, s (default 0.5)")
    s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a further --set for every run (e.g. numerics.spacing=0.02)")
    f = sub.add_parser("flume3d", help="build REPORT/flume3d.html: the 3D flume beside the 2D model with and without "
                       "the side-wall drag, from a campaigns/flume-3d.yaml folder")
    f.add_argument("runs", help="the campaign folder")
    f.add_argument("--out", default="report/flume-3d", help="output folder (default report/flume-3d)")
    a = ap.parse_args(argv)
    if a.cmd == "rest":
        return _rest(a)
    if a.cmd == "flume3d":
        return _flume3d(a)
    from . import report

    try:
        res = report.build(a.campaign, a.out, wcmps=a.wcmps, render=not a.no_render, max_frames=a.max_frames, water=a.water,
                           log=lambda m: print(m, file=sys.stderr))
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {res['index']} with {len(res['figures'])} figures in {res['seconds']:.1f} s")
    for n in res["notes"]:
        print(f"note: {n}")
    return 0


def _flume3d(a) -> int:
    from . import flume3d

    try:
        res = flume3d.build(a.runs, a.out)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {res['index']} with {len(res['figures'])} figures")
    return 0


def _rest(a) -> int:
    from . import rest

    try:
        times = [float(t) for t in a.times.split(",") if t.strip()]
    except ValueError:
        print(f"error: --times {a.times!r}: expected comma-separated seconds", file=sys.stderr)
        return 2
    try:
        res = rest.build(a.runs, a.out, wcmps=a.wcmps, case=a.case, t_end=a.t_end, times=times,
                         snapshot_every=a.snapshot_every, extra=a.set, log=lambda m: print(m, file=sys.stderr))
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {res['page']} with {len(res['figures'])} figures in {res['seconds']:.1f} s")
    for n in res["notes"]:
        print(f"note: {n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
