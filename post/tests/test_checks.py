"""The report's table of hard-case checks (the checks themselves: tests/hard.rs)."""

from wcmps_post.checks import checks_html


def test_checks_table_rows_and_totals():
    base = dict(t_end=1.0, t_last=1.0, rows=11, finite=True, outside=0, lost=0, particles_out=0,
                outflow_volume=0.0, outflow_fraction=0.0, volume_dev=0.004, ke_max=1.0,
                ke_bound=10.0, ke_ratio=0.1, expect={"end": "finish", "max_outflow": 0.0},
                failures=[])
    stopped = {"stopped": "blow-up at t = 0.2 s: try a smaller numerics.cfl"}
    checks = [
        dict(base, name="ok", outcome="done", **{"pass": True}),
        dict(base, name="guard", outcome=stopped, expect={"end": "guard_stop", "max_outflow": 0.0},
             **{"pass": True}),
        dict(base, name="unexpected", outcome=stopped, **{"pass": False},
             failures=["expected to finish, but a guard stopped it: blow-up at t = 0.2 s"]),
        dict(base, name="bad", outcome="done", volume_dev=0.03,
             failures=["fluid volume (with the outflow) off by 3.00 % (allowed 2 %)"], **{"pass": False}),
        dict(base, name="spill", outcome="done", particles_out=3, outflow_volume=3e-4,
             outflow_fraction=0.012, expect={"end": "finish", "max_outflow": 0.05}, **{"pass": True}),
    ]
    h = checks_html(checks)
    assert "<h2>Checks</h2>" in h and h.count("<tr>") == 6
    assert "guard_stop" in h and "try a smaller numerics.cfl" in h
    assert "FAIL: expected to finish, but a guard stopped it" in h
    assert "FAIL: fluid volume (with the outflow) off by 3.00 %" in h and "(10.0 %)" in h
    assert "3.00e-04 (1.20 %, allowed 5.00 %)" in h
    # The stopped case that was not expected to stop is a failure, not counted as a guard's pass.
    assert "5 case(s): 3 passed (1 stopped by a guard, as expected), 2 failed." in h
