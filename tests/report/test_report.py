"""The HTML report: its numbers, its dimensional units, and the page in a real browser.

Oracles: (i) the paper: the junction nb~ of the built-in set lies in the
paper's "between 0.036 and 0.037"; (ii) independent methods: the unstable
band edges against sign changes of the largest real root of the
characteristic polynomial (numpy.roots on a fine grid, tolerance one grid
step); the jump speed placed on a fold against direct enumeration of the
limit cycles (``polynomial_cycles``) just below and above it (the stable cycle
exists below and not above); a helicopter's limit cycle in SI units (``limit_cycles``
on the model in rad/s) against its paper form by hand: the closed-form peak blade lag
angle against sampling ``blade_lag_angles`` over time (rel. 1e-3, sampling error), the
metres against ``x = x~ / gamma`` and the speeds against ``p0 omega~``; (iii) the page opened in
headless Debian chromium: every embedded figure decodes (naturalWidth > 0),
every section is present, and a screenshot is not blank. Skipped, with the
reason, only if chromium is absent (``.ci/run`` installs it); (iv) ``Report.to_dict()`` is
strict JSON (``json.dumps(..., allow_nan=False)``).
"""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from groundres import example, limit_cycles
from groundres.cli import main
from groundres.model.multiblade import characteristic_poly
from groundres.model.units import blade_lag_angles
from groundres.nonlinear.polynomial import polynomial_cycles, polynomial_response
from groundres.report.page import SECTIONS, build_report, write_report
from groundres.status import Status

QUICK = dict(n_speeds=200, check_speeds=2)
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def tongue(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "tongue.html"
    return out, write_report(example("tongue1984"), out, **QUICK)


@pytest.fixture(scope="module")
def hammond():
    return build_report(example("hammond1974_x"), figures=False, **QUICK)


def test_every_section_ran(tongue, hammond):
    for rep in (tongue[1], hammond):
        assert rep.sections == {key: Status.SUCCESS for key, *_ in SECTIONS}, rep.messages
        assert rep.status is Status.SUCCESS and rep.success and rep.message == "success"


def test_the_report_dict_is_strict_json(tongue, hammond):
    """tongue1984's summary held nb_needed NaN and the least lag damping's value and
    nondimensional NaN, margin Infinity (none suffices): not JSON. They are null."""
    for rep in (tongue[1], hammond):
        json.dumps(rep.to_dict(), allow_nan=False)
    linear = tongue[1].to_dict()["summary"]["linear"]
    assert linear["lag_needed"]["status"] == "none_suffices"
    assert linear["nb_needed"] is None and linear["lag_needed"]["margin"] is None


def test_junction_in_the_paper_interval(tongue):
    nb = tongue[1].summary["junction"]["nb_critical"]
    assert 0.036 < nb < 0.037


def test_band_edges_against_polynomial_roots(tongue):
    ex = example("tongue1984")
    grid = np.linspace(*ex.speed_range, 3001)
    growth = np.array([np.roots(characteristic_poly(ex.paper, w)[::-1]).real.max()
                       for w in grid])
    changes = grid[np.flatnonzero(np.diff(np.sign(growth)) != 0)]
    edges = [e for band in tongue[1].summary["linear"]["bands"] for e in band]
    assert len(edges) == len(changes) > 0
    np.testing.assert_allclose(edges, changes, atol=grid[1] - grid[0])


def test_dimensional_units_against_independent_conversions():
    ex = example("hammond1974_x")
    heli = ex.parameters
    model = ex.with_parameters(lag_damper=heli.lag_damper_for(0.01),      # damper degraded:
                               gear_damping=2 * 0.02 * heli.total_mass * heli.p0)  # cycles
    paper = model.paper
    omega = np.linspace(1.0, 3.0, 20)
    lco = polynomial_response(paper, omega)
    k = int(np.argmax(lco.amplitude))
    mode, a, w = lco.mode[k], lco.frequency[k], lco.omega[k]
    t = np.linspace(0, 400 * 2 * np.pi / a, 200_001)
    eta = (mode[1] * np.exp(1j * a * t)).real / paper.kappa
    phi = (mode[2] * np.exp(1j * a * t)).real / paper.kappa
    xi = blade_lag_angles(eta, phi, w * t, 4)[:, 0]
    si = limit_cycles(model, omega * heli.p0)          # the same cycles, in SI units
    c = max(si.cycles, key=lambda c: c.amplitude)
    assert c.lag_amplitude == pytest.approx(np.abs(xi).max(), rel=1e-3)
    assert c.amplitudes["x"] == pytest.approx(lco.amplitude[k] / heli.gamma, rel=1e-12)
    assert c.speed == pytest.approx(w * heli.p0, rel=1e-12)
    assert c.frequency == pytest.approx(a * heli.p0, rel=1e-12)
    assert heli.lag_damper_for(ex.paper.nb) == pytest.approx(4067.5, rel=1e-12)


def test_dimensional_page_has_si_units(hammond):
    page = hammond.html
    for fragment in ("50 to 400 rpm", "N m s/rad", "rad/s", "1/m"):
        assert fragment in page
    nondim = build_report(example("tongue1984"), figures=False, sections=["model"]).html
    assert "This model is nondimensional" in nondim


def test_a_failed_section_is_said_on_the_page_and_the_rest_is_kept(monkeypatch):
    import groundres.report.page as page

    def broken(ctx):
        raise RuntimeError("solver exploded")
    sections = tuple((k, t, broken if k == "junction" else b) for k, t, b in page.SECTIONS)
    monkeypatch.setattr(page, "SECTIONS", sections)
    rep = page.build_report(example("tongue1984"), figures=False,
                            sections=["model", "junction"])
    assert rep.sections == {"model": Status.SUCCESS, "junction": Status.FAILED}
    assert rep.status is Status.FAILED and not rep.success
    assert rep.message == "section junction failed: RuntimeError: solver exploded"
    d = rep.to_dict()
    assert (d["status"], d["success"], d["sections"]) == (
        "failed", False, {"model": "success", "junction": "failed"})
    assert "Section junction: failed." in rep.html
    assert "This section failed: RuntimeError: solver exploded" in rep.html
    assert "hinged mass ratio" in rep.html


def _chromium(tmp_path, *args):
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--no-first-run", "--disable-quic", f"--user-data-dir={tmp_path / 'profile'}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs "
                                              "Debian's chromium for this test)")
def test_page_in_headless_chromium(tongue, tmp_path):
    page, rep = tongue
    n_img = rep.html.count("<img ")
    assert n_img >= 4
    harness = tmp_path / "harness.html"
    harness.write_text(
        "<!DOCTYPE html><html><body><div id='result'>pending</div>"
        f"<iframe id='f' src='{page.as_uri()}' width='1000' height='800'></iframe><script>"
        "document.getElementById('f').onload = function () {"
        " var d = this.contentDocument; var imgs = Array.from(d.images);"
        " var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; });"
        " var ids = Array.from(d.querySelectorAll('section')).map(function (s) {"
        "   return s.id; }).join(',');"
        " document.getElementById('result').textContent ="
        "   'images=' + imgs.length + ' decoded=' + ok.length + ' sections=' + ids; };"
        "</script></body></html>")
    dom = _chromium(tmp_path, "--allow-file-access-from-files", "--virtual-time-budget=15000",
                    "--dump-dom", harness.as_uri())
    assert dom.returncode == 0, dom.stderr[-2000:]
    sections = ",".join(["glance"] + [key for key, *_ in SECTIONS])
    assert f"images={n_img} decoded={n_img} sections={sections}" in dom.stdout, dom.stdout[:500]
    shot = tmp_path / "shot.png"
    res = _chromium(tmp_path, f"--screenshot={shot}", "--window-size=1000,2400", page.as_uri())
    assert res.returncode == 0 and shot.exists(), res.stderr[-2000:]
    import matplotlib.image as mpimg
    pixels = mpimg.imread(shot)[..., :3]
    assert pixels.shape[:2] == (2400, 1000)
    assert (pixels.mean(axis=2) < 0.5).mean() > 0.01     # text and plot lines, not blank


def test_report_command(tmp_path, capsys):
    from groundres.io.reader import shipped_model_path
    out = tmp_path / "h.html"
    assert main(["report", "--model", shipped_model_path("hammond1974_x"), "--out", str(out),
                 "--quick", "--speeds", "100", "--no-figures"]) == 0
    assert "model: ok" in capsys.readouterr().out
    assert "Ground resonance report: hammond1974" in out.read_text()
    assert main(["report", "--example", "tongue1984", "--out", str(tmp_path / "r.txt")]) == 2
    assert "--out must name an .html or .htm file" in capsys.readouterr().err
    assert main(["report", "--example", "nope", "--out", str(out)]) == 2
    assert "example must be one of" in capsys.readouterr().err
    assert not os.path.exists(tmp_path / "r.txt")


def test_dissimilar_rotor_uses_floquet_and_says_what_does_not_apply(tmp_path):
    """One failed lag damper on Hammond's rotor: the page switches to the individual-blade
    equations (1)-(2). Oracle for the band: the largest Floquet exponent changes sign at
    its edges (checked at +-1e-3 inside/outside), and with all dampers intact the Floquet
    route agrees with the multiblade one (no band) in the degradation table."""
    from groundres.linear.floquet import floquet_max_real
    from groundres.io.reader import load_model, shipped_model_path
    text = open(shipped_model_path("hammond1974_x")).read().replace(
        "lag_spring_N_m_per_rad = 0.0", "lag_dampers_N_m_s_per_rad = [4067.5, 4067.5, 4067.5, 0.0]")
    path = tmp_path / "failed.toml"
    path.write_text(text)
    ex = load_model(path)
    rep = build_report(ex, figures=False, sections=["model", "linear", "junction"], **QUICK)
    assert rep.labels() == {"model": "ok", "linear": "ok", "junction": "not applicable"}
    assert rep.sections["junction"] is Status.NOT_APPLICABLE and rep.status is Status.SUCCESS
    assert rep.success and "question of the paper" in rep.html
    (lo, hi), = rep.summary["linear"]["bands"]                 # rad/s (a helicopter)
    for edge, sign in ((lo, -1), (hi, 1)):
        assert floquet_max_real(ex, edge - sign * 1e-3) > 0    # inside
        assert floquet_max_real(ex, edge + sign * 1e-3) < 0    # outside
    (lo_rpm, hi_rpm), = rep.summary["linear"]["bands_rpm"]
    assert lo_rpm == pytest.approx(lo * 30 / np.pi) and hi_rpm == pytest.approx(hi * 30 / np.pi)
    # the paper's nondimensional Floquet route gives the same edges (omega~ = Omega/p0)
    ex_scale = ex.parameters.p0
    assert floquet_max_real(ex.paper, lo / ex_scale + 1e-4) > 0 > floquet_max_real(
        ex.paper, lo / ex_scale - 1e-4)
    intact = build_report(example("hammond1974_x"), figures=False, sections=["linear"],
                          **QUICK)
    assert intact.summary["linear"]["bands"] == []
    assert "<td>none (nominal)</td><td class=\"num\">100 %</td><td>stable</td>" in intact.html
    # one failed damper on the intact page: the same band as the failed model's own page
    assert "<td>any one</td><td class=\"num\">0 %%</td><td>%.4g-%.4g</td>" % (lo_rpm, hi_rpm) in intact.html


def test_jump_up_at_a_subcritical_band_edge(tmp_path):
    """Hammond's helicopter with weak dampers: spinning up from rest, the zero solution loses
    stability at the band's lower edge where only the unstable small cycle meets it, so the
    response must jump up to the large cycle. Oracles: the linear eigenvalues (zero stable
    just below the edge, unstable just above) and direct enumeration of the cycles just above
    the edge (no small stable one; the jump lands on the smallest stable one)."""
    from groundres.io.reader import load_model, shipped_model_path
    from groundres.linear.eigen import max_real_part
    text = open(shipped_model_path("hammond1974_x")).read()
    text = text.replace("gear_damping_N_s_per_m = 51078.7", "gear_damping_N_s_per_m = 4000.0")
    text = text.replace("lag_damper_N_m_s_per_rad = 4067.5", "lag_damper_N_m_s_per_rad = 300.0")
    path = tmp_path / "weak.toml"
    path.write_text(text)
    ex = load_model(path)
    rep = build_report(ex, figures=False, sections=["lco"], **QUICK)
    ups = [j for j in rep.summary["lco"]["jumps"]
           if j["kind"] == "up" and j["direction"] == "increasing"]
    assert len(ups) == 1 and ups[0]["from_amplitude"] == 0.0, rep.summary["lco"]["jumps"]
    w = ups[0]["speed"] / ex.parameters.p0           # rad/s -> the paper's omega~
    assert max_real_part(ex.paper, w - 1e-4) < 0 < max_real_part(ex.paper, w + 1e-4)
    stable = [c.amplitude for c in polynomial_cycles(ex.paper, w + 1e-4).cycles if c.stable]
    assert stable and min(stable) > 0.1
    assert ups[0]["to_amplitude"] * ex.parameters.gamma == pytest.approx(min(stable), rel=0.05)
    assert "Lag angles beyond about 30 deg" in rep.html


def test_the_glance_line_states_the_fuselage_error_over_cycles_and_speeds():
    """The summary said "amplitude error up to 12.3 % at the 11 speeds checked" on
    tongue1984: 11 was the count of cycles (at 6 speeds), and 12.3 % the blade lag's error
    (the x errors of its own table reach 5.4 %). Oracle: the report's own table, its
    "x error, %" column and its speed column, read back from the page."""
    import re

    rep = build_report(example("tongue1984"), figures=False, sections=["lco", "check"],
                       check_speeds=3)
    chk = rep.summary["check"]
    page = rep.html[rep.html.index("Each cycle of"):]
    table = page[:page.index("</table>")]
    head = re.findall(r"<th>(.*?)</th>", table)
    rows = [re.findall(r"<td[^>]*>(.*?)</td>", r) for r in re.findall(r"<tr>(.*?)</tr>", table)]
    rows = [r for r in rows if r]
    col = head.index("x error, %")
    x_err = [abs(float(r[col])) for r in rows if r[col] not in ("", "-", "n/a")]
    assert chk["max_error_percent"] == pytest.approx(max(x_err), abs=0.06)
    assert chk["n_compared"] == len(rows) and chk["n_speeds"] == len({r[0] for r in rows})
    # the two stated apart (which is larger depends on the speeds checked)
    assert (f"fuselage amplitude error up to {chk['max_error_percent']:.1f} %"
            f" (largest blade lag: {chk['max_lag_error_percent']:.1f} %)" in rep.html)


def test_the_glance_error_counts_only_exact_answers_that_settled(monkeypatch):
    """On the 2-bladed hammond1974_hydraulic the summary said "fuselage amplitude error up
    to 6.0 %": the row at 266 rpm, whose simulation was still drifting at its 920 s cap
    (NOT_SETTLED, growth -5.6e-6 1/s), where harmonic balance is within 4e-5 of settled
    simulations at 240 and 300 rpm. Oracle: the comparison's own row statuses: here the
    rows of tongue1984's check plus one copy of its first row marked NOT_SETTLED with a 50 %
    error; the stated error is that of the settled rows, and the unsettled one is said."""
    import dataclasses

    from groundres.status import Status
    from groundres.timedomain import compare as compare_module

    real = compare_module.compare

    def with_unsettled(*a, **k):
        cmp = real(*a, **k)
        bad = dataclasses.replace(cmp.rows[0], status=Status.NOT_SETTLED,
                                  errors=dict(cmp.rows[0].errors, x=0.5))
        return dataclasses.replace(cmp, rows=cmp.rows + (bad,))

    monkeypatch.setattr(compare_module, "compare", with_unsettled)
    rep = build_report(example("tongue1984"), figures=False, sections=["lco", "check"],
                       check_speeds=2)
    chk = rep.summary["check"]
    assert chk["n_unsettled"] == 1
    assert chk["max_error_percent"] < 20.0
    assert "(1 whose exact answer did not settle not counted)" in rep.html


def test_the_check_figure_draws_only_converged_orbits_and_says_decay():
    """At omega~ 1.872 both shootings stall (the table says 'no exact orbit'), yet the check
    figure drew two 'exact periodic orbit' circles at the stalled iterates, and a run that
    decayed to rest as a cross labelled 'settled' (a review). Oracle: the comparison's own
    statuses, read independently of the figure."""
    import matplotlib

    matplotlib.use("Agg")
    from groundres import compare
    from groundres.io.units import Units
    from groundres.plots.report_figs import check_figure

    t = example("tongue1984")
    cmp = compare(t, [1.872], method="polynomial")
    assert cmp.rows and not any(r.orbit is not None and r.orbit.success for r in cmp.rows)
    decayed = [r for r in cmp.rows if r.simulation is not None
               and r.simulation.status is Status.DECAYED]
    assert decayed
    fig = check_figure(cmp, None, Units(t, "omega"))
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    assert "exact periodic orbit (shooting)" not in lines
    assert "simulation of the exact equations, settled" not in lines
    assert len(lines["simulation of the exact equations, decayed to rest"].get_xdata()) == \
        len(decayed)


def test_the_summary_gives_the_largest_translation_of_an_xy_helicopter():
    """The summary said 'Largest stable limit cycle: 12.6 mm (x)' for hammond1974_failed,
    whose y swings 26.7 mm (a review). Oracle: harmonic balance at the summary's speed, the
    largest of x and y (converged in the harmonic count; the branch's fixed (7, 5) is
    within 0.5 % of it, docs/nonlinear_elements.md)."""
    rep = build_report(example("hammond1974_failed"), figures=False, n_speeds=40,
                       check_speeds=2, sections=("lco",))
    top = rep.summary["lco"]["largest_stable"]
    assert top["coordinate"] == "y"
    cyc = limit_cycles(example("hammond1974_failed"), top["speed"]).cycles
    best = max(max(c.amplitudes["x"], c.amplitudes["y"]) for c in cyc if c.stable)
    assert top["amplitude"] == pytest.approx(best, rel=5e-3)


def test_the_linear_section_states_the_peak_speed_in_the_page_unit():
    """The page is in rpm, and its 'none suffices' sentence said 'at 18.0806 rad/s' (the
    library's message, in the model's unit; a review), and the gear dampers' unit 'N s/m or
    N m s/rad' for two translations. Oracle: the result's own peak_speed converted
    independently (rpm = rad/s * 30 / pi)."""
    import math

    from groundres.linear.design import stabilising_damping

    model = example("hammond1974_hydraulic")
    rep = build_report(model, figures=False, n_speeds=40, sections=("linear",))
    lag = stabilising_damping(model, "lag", *model.speed_range)
    assert lag.status.code == "none_suffices"
    rpm = lag.peak_speed * 30.0 / math.pi
    assert f"at {rpm:.6g} rpm" in rep.html and "rad/s)" not in rep.html.split("stabilises")[1][:80]
    import re

    assert "N s/m or N m s/rad" not in rep.html
    assert re.search(r"x [0-9.e+]+ N s/m, y [0-9.e+]+ N s/m", rep.html)


def test_the_check_speeds_take_each_branch_peak_and_no_vanishing_cycle():
    """hammond1974_hydraulic's check spent two of six speeds on cycles of 1e-9 to 1e-6 m at
    its band edges and none on the first band's peak (1.87 mm at 150 rpm; a review).
    Oracle: the limit-cycle section's own branches: each checked speed's cycle is at
    least 5 % of the largest, and each branch's peak speed is among those checked."""
    import re

    from groundres.model.units import rad_s_to_rpm

    rep = build_report(example("hammond1974_hydraulic"), figures=False, n_speeds=60,
                       sections=["lco", "check"], check_speeds=5)
    page = rep.html[rep.html.index("Each cycle of"):]
    table = page[:page.index("</table>")]
    rows = [re.findall(r"<td[^>]*>(.*?)</td>", r) for r in re.findall(r"<tr>(.*?)</tr>", table)]
    checked = np.array([float(r[0]) for r in rows if r])
    from groundres import branches

    d = branches(example("hammond1974_hydraulic"))
    sizes = [np.maximum(b.amplitudes["x"], b.amplitudes["y"]) for b in d.branches]
    top = max(float(np.max(s)) for s in sizes)
    for b, s in zip(d.branches, sizes):
        peak = float(rad_s_to_rpm(b.speed[int(np.argmax(s))]))
        assert np.min(np.abs(checked - peak)) < 0.1, (peak, checked)
    for r in rows:                                 # x, y approximate, m
        if r:
            assert max(float(r[1]), float(r[2])) >= 0.05 * top * 0.99, r
