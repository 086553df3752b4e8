"""`python -m wcmps_post report CAMPAIGN --out report`: the study's report from a campaign folder."""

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
    a = ap.parse_args(argv)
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


if __name__ == "__main__":
    sys.exit(main())
