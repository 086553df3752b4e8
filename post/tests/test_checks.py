"""The report's table of hard-case checks (the checks themselves: tests/hard.rs)."""

from wcmps_post.checks import checks_html


def test_checks_table_rows_and_totals():
    base = dict(t_end=1.0, t_last=1.0, rows=11, finite=True, outside=0, lost=0,
                volume_dev=0.004, ke_max=1.0, ke_bound=10.0, failures=[])
    checks = [
        dict(base, name="ok", outcome="done", **{"pass": True}),
        dict(base, name="guard", outcome={"stopped": "blow-up at t = 0.2 s: try a smaller numerics.cfl"},
             **{"pass": True}),
        dict(base, name="bad", outcome="done", volume_dev=0.03,
             failures=["fluid volume off by 3.00 % (allowed 2 %)"], **{"pass": False}),
    ]
    h = checks_html(checks)
    assert "<h2>Checks</h2>" in h and h.count("<tr>") == 4
    assert "stopped by a guard" in h and "try a smaller numerics.cfl" in h
    assert "FAIL: fluid volume off by 3.00 %" in h and "(10.0 %)" in h
    assert "3 case(s): 2 passed (1 stopped by a guard), 1 failed." in h
