"""The probability of ground resonance with uncertain parameters (studies.reliability).

Oracles (none of them computed by the code under test):

* **one normal parameter across a known boundary**: Hammond's helicopter with only
  the lag damper uncertain, ``C ~ N(mu, sigma)``. At 250 rpm the rotor is unstable
  exactly when ``C < c*``, the least lag damping for stability there, found
  independently by Brent's method on :func:`groundres.linear.growth_rate` (the
  precondition that the growth changes sign only there over the sampled range is
  checked on a grid). So ``P = Phi((c* - mu) / sigma)``: it must lie in the
  reported 95% interval, and the estimate within 0.01 of it (QMC with 4096
  points: the error is far below the binomial one).
* **failed dampers**: with each of the 4 dampers failing with probability p and
  all else fixed, at a speed where any failure pattern is unstable (checked for
  all 15 patterns by Floquet theory) and the intact rotor stable,
  ``P = 1 - (1 - p)^4`` exactly in the limit; it must lie in the interval.
* **the vectorised kernel** (interpolated matrices, stacked eigenvalues) against
  the per-model multiblade eigenvalues of :func:`groundres.linear.growth_rate`,
  to 1e-9 relative.
* **resumability**: a run interrupted after one chunk and resumed equals an
  uninterrupted run, bit for bit.
* **the command line**: JSON equal to the library's result; bad inputs exit 2 with
  one line naming the key.
* **limit cycles above a bound**: the outcome rule against the cycles of
  equivalent linearisation at a case with a threshold cycle below a stable one; and
  the probability for the paper's model by equivalent linearisation against the
  describing-function threshold (closed-form polynomial route), sample by sample and
  as a stratified count; the fast path (``method="auto"``: the paper's polynomial on
  that model) gives the same outcome for every sample.
* **other spellings** of the distributions: the same objects built by hand.
"""

import dataclasses
import itertools
import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.stats import norm

from groundres import Status
from groundres.cli import main
from groundres.errors import ModelError
from groundres.io.reader import load_model, shipped_model_path
from groundres.linear.bands import growth_rate
from groundres.linear.floquet import floquet_max_real
from groundres.model.ground import as_model
from groundres.model.units import rpm_to_rad_s
from groundres.numerics.distributions import LogNormal, Normal, TruncatedNormal, Uniform
from groundres.studies import growth, reliability as rel
from groundres.studies.cycle_risk import _ends_above
from groundres.studies.uncertainty import SampledModels, Uncertainty, read_uncertainty

W250 = float(rpm_to_rad_s(250.0))
LAG = "lag_damper_N_m_s_per_rad"


@pytest.fixture(scope="module")
def hammond():
    return load_model(shipped_model_path("hammond1974"))


def _lag_growth(ground, c, w):
    return growth_rate(ground.with_rotor(ground.rotor.with_all(lag_damper=c)), w)


def test_one_normal_parameter_matches_the_normal_cdf_at_the_boundary(hammond):
    ground = as_model(hammond, linear=True)
    c_star = brentq(lambda c: _lag_growth(ground, c, W250), 10.0, 4067.5, xtol=1e-10)
    mu, sigma = 1.05 * c_star, 0.1 * c_star
    grid = np.linspace(mu - 8.3 * sigma, mu + 8.3 * sigma, 41)
    signs = np.array([_lag_growth(ground, c, W250) > 0 for c in grid])
    assert np.array_equal(signs, grid < c_star)           # the precondition of the oracle
    u = Uncertainty(parameters={LAG: Normal(mu, sigma)}, fields={LAG: "lag_damper"})
    res = rel.reliability(hammond, u, [W250 * 0.8, W250], samples=4096, seed=3,
                          sobol_samples=0)
    exact = norm.cdf((c_star - mu) / sigma)
    assert res.success and res.lower[1] <= exact <= res.upper[1]
    assert abs(res.probability[1] - exact) < 0.01
    assert res.anywhere.estimate >= res.probability[1]


def test_failed_dampers_give_one_minus_the_survival_probability(hammond):
    ground = as_model(hammond, linear=True)
    assert growth_rate(ground, W250) < 0
    for pattern in itertools.product((0, 1), repeat=4):
        if any(pattern):
            rotor = ground.rotor
            for k in np.flatnonzero(pattern):
                rotor = rotor.with_blade(int(k), lag_damper=0.0)
            assert floquet_max_real(ground.with_rotor(rotor), W250) > 0
    p = 0.05
    u = Uncertainty(parameters={}, fields={}, failure_probability=p, n_blades=4)
    res = rel.reliability(hammond, u, [W250], samples=2048, seed=5, sobol_samples=0,
                          interval="clopper-pearson")
    exact = 1.0 - (1.0 - p) ** 4
    assert res.lower[0] <= exact <= res.upper[0]
    assert abs(res.probability[0] - exact) < 0.01
    failed = np.column_stack([res.inputs[n] for n in u.failure_names]).any(axis=1)
    assert np.array_equal(res.growth[:, 0] > 0, failed)


def test_vectorised_kernel_equals_the_per_model_eigenvalues(hammond):
    params = {"gear_damping_N_s_per_m": Normal(51078.7, 5000.0),
              LAG: LogNormal(4067.5, 0.4), "fuselage_mass_kg": Uniform(7500.0, 8500.0),
              "hinge_offset_m": Uniform(0.2, 0.4)}
    fields = {"gear_damping_N_s_per_m": "gear_damping", LAG: "lag_damper",
              "fuselage_mass_kg": "fuselage_mass", "hinge_offset_m": "hinge_offset"}
    models = SampledModels(hammond, Uncertainty(parameters=params, fields=fields))
    rng = np.random.default_rng(0)
    values = {k: d.ppf(rng.uniform(0.01, 0.99, 6)) for k, d in params.items()}
    speeds = rpm_to_rad_s(np.array([120.0, 250.0, 380.0]))
    got = growth.growth_rates(models.multiblade(values), speeds, threads=2)
    for i in range(6):
        ground = models.model({k: v[i] for k, v in values.items()})
        want = [growth_rate(ground, w) for w in speeds]
        assert np.allclose(got[i], want, rtol=1e-9, atol=1e-12)
    assert models._interpolant(tuple(params)) is not None    # the exact route was taken


def test_an_interrupted_run_resumes_to_the_same_result(hammond, tmp_path, monkeypatch):
    u = Uncertainty(parameters={LAG: LogNormal(3000.0, 0.3)}, fields={LAG: "lag_damper"})
    speeds = rpm_to_rad_s(np.linspace(150.0, 350.0, 9))
    ref = rel.reliability(hammond, u, speeds, samples=256, seed=1, chunk_size=64,
                          sobol_samples=0)
    out = tmp_path / "r.nc"
    real, calls = rel.compute_chunk, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(rel, "compute_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        rel.reliability(hammond, u, speeds, samples=256, seed=1, chunk_size=64,
                        sobol_samples=0, out=out)
    monkeypatch.setattr(rel, "compute_chunk", real)
    assert not out.exists()
    res = rel.reliability(hammond, u, speeds, samples=256, seed=1, chunk_size=64,
                          sobol_samples=0, out=out)
    assert (res.skipped_chunks, res.computed_chunks) == (1, 3)
    assert np.array_equal(res.growth, ref.growth)
    import xarray as xr
    with xr.open_dataset(out) as ds:
        assert np.array_equal(ds["probability_unstable"].values, ref.probability)
        assert set(ds["sample_status"].values) == {"success"}          # names in the file
    assert (res.sample_status == Status.SUCCESS).all()


_FILE = """
[groundres]
kind = "helicopter"
name = "small"

[helicopter]
n_blades = 4
blade_mass_kg = 94.9
first_moment_kg_m = 289.1
lag_inertia_kg_m2 = 1084.7
hinge_offset_m = 0.3048
lag_damper_N_m_s_per_rad = 4067.5
fuselage_mass_kg = 8026.6
gear_stiffness_N_per_m = 1240481.8
gear_damping_N_s_per_m = 51078.7

[speeds]
rpm = [150.0, 350.0]

[uncertainty]
samples = 256
seed = 2

[uncertainty.parameters]
{params}
"""
_PARAMS = ('lag_damper_N_m_s_per_rad = {distribution = "lognormal", median = 3000.0, '
           'log_std = 0.4}\n'
           'gear_damping_N_s_per_m = {distribution = "truncated_normal", mean = 5.0e4, '
           'std = 1.0e4, low = 1.0e4}')


def _write(tmp_path, params=_PARAMS, extra=""):
    path = tmp_path / "m.toml"
    path.write_text(_FILE.format(params=params) + extra)
    return str(path)


def test_cli_json_is_the_library_result(tmp_path, capsys):
    path = _write(tmp_path)
    assert main(["reliability", "--model", path, "--rpm", "150:350:5", "--sobol", "64",
                 "--json"]) == 0
    out, err = capsys.readouterr()
    data = json.loads(out)
    model = load_model(path)
    res = rel.reliability(model, read_uncertainty(path, model),
                          rpm_to_rad_s(np.linspace(150, 350, 5)), seed=2, sobol_samples=64)
    assert data["command"] == "reliability" and data["model"]["name"] == "small"
    assert data["units"]["speed"] == "rpm"
    assert data["speeds"] == pytest.approx(list(np.linspace(150, 350, 5)))
    assert data["speeds_rpm"] == pytest.approx(list(np.linspace(150, 350, 5)))
    assert data["probability_unstable"] == res.probability.tolist()
    assert data["confidence_interval"]["lower"] == res.lower.tolist()
    assert data["confidence_interval"]["upper"] == res.upper.tolist()
    assert (data["samples"], data["method"], data["status"]) == (256, "qmc", "success")
    assert set(data["sobol"]) == {LAG, "gear_damping_N_s_per_m"}
    assert data["sobol"][LAG]["total"] > data["sobol"]["gear_damping_N_s_per_m"]["total"]


@pytest.mark.parametrize("params, extra, words", [
    ('lag_damper_N_m_s_per_rad = {distribution = "normal", mean = 3000.0, std = -1.0}', "",
     ["lag_damper_N_m_s_per_rad", "std", "-1"]),
    ('lag_damper_N_m_s_per_rad = {distribution = "normal", mean = 3000.0, std = 1000.0}', "",
     ["lag_damper_N_m_s_per_rad", "allowed range", "[0, inf)"]),
    ('blade_count = {distribution = "uniform", low = 1.0, high = 2.0}', "",
     ["blade_count", "allowed"]),
    ('lag_damper_N_m_s_per_rad = {distribution = "cauchy", mean = 1.0}', "",
     ["lag_damper_N_m_s_per_rad", "cauchy"]),
    ('lag_damper_N_m_s_per_rad = {distribution = "lognormal", mean = 3000.0, log_std = 0.2}',
     "", ["lag_damper_N_m_s_per_rad", "mean = 3000.0", "log_std = 0.2", "not a mix"]),
    ('lag_damper_N_m_s_per_rad = {distribution = "truncnorml", mean = 3000.0, std = 100.0}',
     "", ["lag_damper_N_m_s_per_rad", "'truncnorml'", "'truncated'"]),
    (_PARAMS, "\n[uncertainty.lag_damper_failure]\nprobability = 1.5\n",
     ["lag_damper_failure", "probability", "1.5", "[0, 1]"]),
])
def test_cli_bad_input_exits_2_with_one_line_naming_the_key(tmp_path, capsys, params, extra,
                                                             words):
    path = _write(tmp_path, params, extra)
    assert main(["reliability", "--model", path, "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and path in err
    for word in words:
        assert word in err


def test_a_file_without_the_table_or_a_bad_option_is_refused(tmp_path, capsys):
    path = tmp_path / "plain.toml"
    path.write_text(_FILE.split("[uncertainty]")[0])
    assert main(["reliability", "--model", str(path)]) == 2
    assert "[uncertainty]" in capsys.readouterr().err
    good = _write(tmp_path)
    for argv, word in ((["--samples", "0"], "--samples"), (["--out", "x.txt"], "--out"),
                       (["--confidence", "1.5"], "--confidence")):
        assert main(["reliability", "--model", good, *argv]) == 2
        assert word in capsys.readouterr().err


def test_a_byte_order_mark_before_the_uncertainty_file(tmp_path):
    """The [uncertainty] table is read with the model file's own checks (it was read again
    by tomllib, and a byte-order mark the model reader skips ended in a TOMLDecodeError
    traceback)."""
    plain = read_uncertainty(_write(tmp_path))
    path = tmp_path / "bom.toml"
    path.write_text("\ufeff" + open(_write(tmp_path)).read(), encoding="utf-8")
    u = read_uncertainty(str(path))
    assert u.fields == plain.fields and u.samples == plain.samples


def test_read_uncertainty_parses_the_documented_format(tmp_path):
    path = _write(tmp_path, extra="\n[uncertainty.lag_damper_failure]\nprobability = 0.01\n")
    u = read_uncertainty(path)
    assert u.fields == {LAG: "lag_damper", "gear_damping_N_s_per_m": "gear_damping"}
    assert u.parameters["gear_damping_N_s_per_m"].kind == "truncnorm"
    assert (u.samples, u.seed, u.method, u.failure_probability) == (256, 2, "qmc", 0.01)
    assert u.failure_names == tuple(f"lag_damper_failed_{k}" for k in range(1, 5))
    with pytest.raises(ModelError, match="seed must be given"):
        rel.reliability(load_model(path), dataclasses.replace(u, seed=None), [W250],
                        out=tmp_path / "o.nc")
    assert math.isclose(u.distributions()["lag_damper_failed_2"].p, 0.01)


def test_other_spellings_of_lognormal_and_truncated_normal_are_read(tmp_path):
    """Oracle: the distributions built by hand from the same numbers."""
    path = _write(tmp_path, 'lag_damper_N_m_s_per_rad = {distribution = "lognormal", '
                            'mean = 3000.0, std = 600.0}\n'
                            'gear_damping_N_s_per_m = {dist = "truncated", mean = 5.0e4, '
                            'std = 1.0e4, low = 1.0e4}\n'
                            'fuselage_mass_kg = {dist = "truncnormal", mean = 8000.0, '
                            'std = 300.0, low = 7000.0, high = 9000.0}')
    u = read_uncertainty(path)
    assert u.parameters[LAG] == LogNormal.from_mean_cv(3000.0, 0.2)
    assert u.parameters["gear_damping_N_s_per_m"] == TruncatedNormal(5.0e4, 1.0e4, low=1.0e4)
    assert u.parameters["fuselage_mass_kg"] == TruncatedNormal(8000.0, 300.0, 7000.0, 9000.0)


def test_the_documented_uncertainty_block_reads_as_documented(tmp_path):
    """docs/reliability.md's TOML blocks, appended to hammond1974.toml and
    hammond1974_x.toml as the page says. Oracle: the distributions the page's table
    describes, built by hand."""
    import pathlib
    import re

    doc = pathlib.Path(__file__).parents[2] / "docs" / "reliability.md"
    blocks = re.findall(r"```toml\n(.*?)```", doc.read_text(), re.S)
    path = tmp_path / "heli.toml"
    path.write_text(open(shipped_model_path("hammond1974")).read() + "\n" + blocks[0])
    u = read_uncertainty(path)
    assert (u.samples, u.method, u.seed, u.failure_probability) == (4096, "qmc", 1, 0.01)
    assert u.parameters == {
        LAG: LogNormal.from_mean_cv(4067.5, 1200.0 / 4067.5),
        "gear_damping_N_s_per_m": TruncatedNormal(51078.7, 8000.0, low=20000.0),
        "fuselage_mass_kg": Uniform(7500.0, 8500.0),
        "gear_stiffness_N_per_m": Normal(1.24e6, 5.0e4)}
    path.write_text(open(shipped_model_path("hammond1974_x")).read() + "\n" + blocks[1])
    assert read_uncertainty(path).parameters == {
        LAG: LogNormal.from_mean_cv(600.0, 0.25),
        "gear_damping_N_s_per_m": Uniform(4000.0, 6000.0)}


def test_limit_cycle_risk_follows_the_cycles_of_the_equivalent_linearisation():
    """Hammond x-only (hydraulic gear damper), lag damper 500 N m s/rad, gear damping
    5000 N s/m, 200 rpm: linearly stable with an unstable cycle (the threshold, 1.6 cm)
    below a stable one (4.6 cm), both from equivalent linearisation. Oracle (property of
    the rule): a disturbance below the threshold decays (P = 0); above it the motion
    settles on the stable cycle, so P = 1 for a bound below that cycle, 0 above it.
    The rule is checked on the three cases, the whole path (sampled SI models,
    chunks) on the middle one, by equivalent linearisation and by the fast path."""
    from groundres.nonlinear.limit_cycles import limit_cycles

    model = load_model(shipped_model_path("hammond1974_x")).with_parameters(
        gear_damping=5000.0)
    w = float(rpm_to_rad_s(200.0))
    u = Uncertainty(parameters={LAG: Uniform(499.999, 500.001)}, fields={LAG: "lag_damper"})
    ground = SampledModels(model, u).model({LAG: 500.0}, linear=False)
    cycles = limit_cycles(ground, w, method="el").cycles
    amps = sorted((c.amplitudes["x"], c.stable) for c in cycles)
    assert [s for _, s in amps] == [False, True]
    (a_u, _), (a_s, _) = amps
    for d, bound, p in ((0.5 * a_u, 0.1 * a_u, 0.0), (0.5 * (a_u + a_s), a_u, 1.0),
                        (0.5 * (a_u + a_s), 2.0 * a_s, 0.0)):
        assert _ends_above(cycles, False, d, bound, "x") == bool(p)
    for method in ("el", "auto"):
        res = rel.limit_cycle_risk(model, u, [w], disturbance=0.5 * (a_u + a_s), bound=a_u,
                                   samples=2, seed=0, cycle_method=method)
        assert res.method == {"el": "el", "auto": "polynomial"}[method]
        # equivalent_cycles may miss a cycle at some samples: flagged, never counted
        assert (res.sample_status == Status.SUCCESS).sum() >= 1
        assert res.probability[0] == 1.0
        assert res.success or "do not alternate" in res.message


def test_limit_cycle_risk_of_a_disturbance_against_the_describing_function_threshold():
    """The paper's model at omega~ 5, nb ~ U(0.02, 0.05): rest is linearly stable, with
    an unstable describing-function cycle (the threshold a_u(nb)) below a stable one
    (above x~ 1.9) for every nb of the range. A disturbance of x~ 0.4 with a bound of
    x~ 1 ends on the stable cycle exactly when a_u(nb) < 0.4, i.e. nb < nb*, nb* found
    here by Brent's method on :func:`groundres.nonlinear.polynomial.polynomial_cycles` (the
    closed-form polynomial route, independent of the equivalent linearisation under
    test). Oracle: each sample's outcome is the describing function's, and the count
    over 4 scrambled Sobol' points (one per quarter of the range) is floor or ceil of
    4 P, P = (nb* - 0.02) / 0.03. The fast path (the polynomial, chosen by "auto") gives
    the same outcome at every sample."""
    from groundres.nonlinear.polynomial import polynomial_cycles

    model = load_model(shipped_model_path("tongue1984"))

    def df(nb):
        return polynomial_cycles(model.paper.with_(nb=nb), 5.0).cycles

    for nb in (0.02, 0.05):
        assert [c.stable for c in df(nb)] == [False, True] and df(nb)[1].amplitude > 1.9
    nb_star = brentq(lambda nb: df(nb)[0].amplitude - 0.4, 0.02, 0.05, xtol=1e-12)
    exact = (nb_star - 0.02) / 0.03
    u = Uncertainty(parameters={"nb": Uniform(0.02, 0.05)}, fields={"nb": "nb"})
    res = rel.limit_cycle_risk(model, u, [5.0], disturbance=0.4, bound=1.0, samples=4,
                               seed=0, cycle_method="el")
    nb = res.inputs["nb"]
    assert res.success and np.abs(nb - nb_star).min() > 2e-4
    assert np.array_equal(res.exceed[:, 0], nb < nb_star)
    assert math.floor(4 * exact) <= 4 * res.probability[0] <= math.ceil(4 * exact)
    assert res.lower[0] <= exact <= res.upper[0]
    assert res.convergence.estimates[-1, 0] == res.probability[0]
    fast = rel.limit_cycle_risk(model, u, [5.0], disturbance=0.4, bound=1.0, samples=4, seed=0)
    assert fast.method == "polynomial" and np.array_equal(fast.exceed, res.exceed)


def test_a_damaged_stored_chunk_is_recomputed_and_counted(hammond, tmp_path):
    """A chunk file altered on disk fails its checksum: recomputed, counted, said, and
    the result equals the undamaged one bit for bit."""
    u = Uncertainty(parameters={LAG: LogNormal(3000.0, 0.3)}, fields={LAG: "lag_damper"})
    speeds = rpm_to_rad_s(np.linspace(150.0, 350.0, 5))
    out = tmp_path / "d.nc"
    kw = dict(samples=128, seed=3, chunk_size=32, sobol_samples=0)
    partial = rel.reliability(hammond, u, speeds, out=out, **kw)
    out.unlink()                                  # as after an interruption: parts kept
    chunk = next((tmp_path / "d.nc.parts").glob("chunk_*.npz"))
    chunk.write_bytes(chunk.read_bytes()[:-7] + b"damaged")
    res = rel.reliability(hammond, u, speeds, out=out, **kw)
    assert res.recomputed_chunks == 1 and "1 stored chunk recomputed" in res.store_message
    assert (res.skipped_chunks, res.computed_chunks) == (3, 1)
    assert np.array_equal(res.growth, partial.growth)


def test_seeded_sample_cycles_equal_the_full_search():
    """The limit-cycle risk's harmonic-balance shortcut (each sample seeded by the cycles of
    the nearest sample solved before it, the first by the model at the medians) against the
    full search (equivalent-linearisation seeds) of each sample on its own: the same cycles,
    amplitudes to 1e-6, the same stability, at samples spread over the distributions (5 %
    to 95 % quantiles), on hammond1974_hydraulic at two speeds in its band."""
    from groundres.nonlinear.branches import BRANCH_HARMONICS
    from groundres.nonlinear.harmonic_cycles import harmonic_cycles
    from groundres.studies.cycle_risk import NEUTRAL, sample_cycles

    model = load_model(shipped_model_path("hammond1974_hydraulic"))
    u = Uncertainty(parameters={LAG: LogNormal.from_mean_cv(4067.5, 0.3),
                                "gear_damping_N_s_per_m": Normal(51078.7, 8000.0)},
                    fields={LAG: "lag_damper", "gear_damping_N_s_per_m": "gear_damping"})
    models = SampledModels(model, u)
    cache, h = {}, BRANCH_HARMONICS["multiblade"]
    for w in (float(rpm_to_rad_s(240.0)), float(rpm_to_rad_s(290.0))):
        for q1, q2 in ((0.05, 0.95), (0.5, 0.5), (0.95, 0.05), (0.3, 0.7)):
            row = {LAG: u.parameters[LAG].ppf(q1),
                   "gear_damping_N_s_per_m": u.parameters["gear_damping_N_s_per_m"].ppf(q2)}
            ground = models.model(row, linear=False)
            unstable = growth_rate(models.model(row), w) > NEUTRAL * w
            fast = sample_cycles(models, ground, row, (), w, unstable, "hb", cache)
            full = harmonic_cycles(ground, w, harmonics=h, tol=None).cycles
            assert len(fast) == len(full) >= 1, (w, row)
            for a, b in zip(sorted(fast, key=lambda c: c.amplitude),
                            sorted(full, key=lambda c: max(c.body_amplitudes.values()))):
                assert a.stable == b.stable
                for name in ("x", "y"):
                    assert a.amplitudes[name] == pytest.approx(b.body_amplitudes[name],
                                                               rel=1e-6)
    # the shortcut was taken: seeded solves were kept for later samples
    assert all(len(v[1]) > 1 for v in cache.values())


def test_rotated_failure_patterns_share_their_dynamics(hammond):
    """Oracle (a symmetry of the physics, checked here on the Floquet exponents and the
    limit cycles): renumbering identical blades is a shift of the rotor azimuth, so a
    failure pattern and its rotations have the same growth rate and the same fuselage
    limit cycles; canonical_failures maps every rotation to one pattern."""
    from groundres.nonlinear.limit_cycles import limit_cycles

    models = SampledModels(hammond, Uncertainty(parameters={}, fields={}, n_blades=4))
    assert models.canonical_failures((2,)) == (0,)
    assert models.canonical_failures((0, 3)) == (0, 1)
    assert models.canonical_failures((3, 1)) == (0, 2)
    assert models.canonical_failures((1, 2, 3)) == (0, 1, 2)
    assert models.canonical_failures(()) == ()
    w = float(rpm_to_rad_s(260.0))
    rates = [floquet_max_real(models.model({}, f), w) for f in ((0,), (1,), (2,), (3,))]
    assert np.ptp(rates) < 1e-9 * abs(rates[0])
    hyd = SampledModels(load_model(shipped_model_path("hammond1974_hydraulic")),
                        Uncertainty(parameters={}, fields={}, n_blades=4))
    amps = [sorted(c.amplitudes["x"] for c in
                   limit_cycles(hyd.model({}, f, linear=False), w).cycles)
            for f in ((1,), (3,))]
    assert len(amps[0]) == len(amps[1]) >= 1
    assert np.allclose(amps[0], amps[1], rtol=1e-6)
    # blades that differ before the failures: no rotation is equivalent
    odd = SampledModels(hammond.with_rotor(hammond.rotor.with_blade(1, lag_damper=3000.0)),
                        Uncertainty(parameters={}, fields={}, n_blades=4))
    assert odd.canonical_failures((2,)) == (2,)


def test_rpm_form_is_the_same_study(hammond):
    """speeds by rpm = the same speeds in rad/s (pi/30): the same samples, the same
    probabilities; rpm on a scaled model, or both forms, refused by name."""
    u = Uncertainty(parameters={LAG: LogNormal(3000.0, 0.3)}, fields={LAG: "lag_damper"})
    a = rel.reliability(hammond, u, rpm_to_rad_s(np.array([200.0, 250.0])), samples=64,
                        seed=1, sobol_samples=0)
    b = rel.reliability(hammond, u, rpm=[200.0, 250.0], samples=64, seed=1, sobol_samples=0)
    assert np.array_equal(a.speeds, b.speeds) and np.array_equal(a.growth, b.growth)
    with pytest.raises(ModelError, match="not both"):
        rel.reliability(hammond, u, [20.0], rpm=[200.0], samples=4, sobol_samples=0)


def test_a_key_set_blade_by_blade_is_refused_not_dropped():
    """hammond1974_failed gives its lag dampers blade by blade (lag_dampers), which the
    scalar lag_damper would not change: a change or an uncertainty of it was accepted and
    did nothing (the growth rates of 2277-6885 N m s/rad samples all 0.31-0.34 1/s).
    Oracle: the rotor's own lag dampers - what a change must move - and the refusal."""
    failed = load_model(shipped_model_path("hammond1974_failed"))
    with pytest.raises(ModelError, match="lag_damper is set blade by blade"):
        failed.with_parameters(lag_damper=20000.0)
    with pytest.raises(ModelError, match="lag_damper and lag_dampers both given"):
        failed.with_parameters(lag_damper=1000.0, lag_dampers=(1.0, 2.0, 3.0, 4.0))
    cleared = failed.with_parameters(lag_damper=1000.0, lag_dampers=None)
    assert list(cleared.rotor.column("lag_damper")) == [1000.0] * 4
    moved = failed.with_parameters(lag_dampers=(0.0, 5000.0, 5000.0, 5000.0))
    assert list(moved.rotor.column("lag_damper")) == [0.0, 5000.0, 5000.0, 5000.0]
    uniform = load_model(shipped_model_path("hammond1974"))
    assert set(uniform.with_parameters(lag_damper=20000.0).rotor.column("lag_damper")) == \
        {20000.0}
    unc = Uncertainty(parameters={"lag_damper_N_m_s_per_rad": LogNormal(4067.5, 1200.0)},
                      fields={"lag_damper_N_m_s_per_rad": "lag_damper"}, n_blades=4)
    SampledModels(uniform, unc)                      # a key this model can vary
    with pytest.raises(ModelError, match="cannot be varied.*blade by blade"):
        rel.reliability(failed, unc, rpm=[250.0], samples=8, sobol_samples=0)


def test_an_uncertainty_of_the_other_model_kind_is_refused_for_what_it_is():
    """An uncertainty read from an SI helicopter file applied to the nondimensional
    tongue1984 (or one of the paper's groups applied to an SI model) was refused as
    "'tongue1984' sets it blade by blade (lag_dampers)", which tongue1984 does not: it
    has no lag_damper at all. Oracle: the models' own descriptions - tongue1984 is a
    PaperForm with no per-blade values, hammond1974 a Helicopter - and the keys each
    model's file kind accepts."""
    tongue = load_model(shipped_model_path("tongue1984"))
    assert tongue.paper is not None and tongue.parameters.blade_damping is None
    si = Uncertainty(parameters={LAG: LogNormal(4067.5, 1200.0)},
                     fields={LAG: "lag_damper"}, n_blades=4)
    with pytest.raises(ModelError) as err:
        rel.reliability(tongue, si, [1.3], samples=8, sobol_samples=0)
    text = str(err.value)
    assert "blade by blade" not in text
    assert (f"{LAG} is a key of an SI (helicopter) model file, but 'tongue1984' is a "
            f"nondimensional (the paper's groups) model; the keys it accepts: "
            f"epsilon, nu0, n0, nb, pb0, kappa") in text
    groups = Uncertainty(parameters={"nb": Uniform(0.02, 0.06)}, fields={"nb": "nb"})
    hammond = load_model(shipped_model_path("hammond1974"))
    with pytest.raises(ModelError, match=r"nb is a key of a nondimensional \(the paper's "
                                         r"groups\) model file, but 'hammond1974' is an SI "
                                         r"\(helicopter\) model; the keys it accepts: "
                                         r"blade_mass_kg, .*lag_damper_N_m_s_per_rad"):
        rel.reliability(hammond, groups, rpm=[250.0], samples=8, sobol_samples=0)


def test_the_limit_cycle_method_applies_to_samples_with_a_failed_damper():
    """hammond1974_x has the paper's form, so 'auto' took the polynomial route; a sample
    with a failed lag damper has dissimilar blades and no paper form, and each such
    evaluation failed ("method 'polynomial' does not apply", exit 3, the probability over
    the other samples: found by a new-user review with a model file of their own). Oracle:
    the methods that apply to the intact model and to one with a failed damper."""
    from groundres.nonlinear.limit_cycles import methods_for
    from groundres.studies.cycle_risk import LimitCycleBound, check_limit_cycle

    model = load_model(shipped_model_path("hammond1974_x"))
    u = Uncertainty(parameters={LAG: LogNormal.from_mean_cv(4067.5, 0.1)},
                    fields={LAG: "lag_damper"}, failure_probability=0.01,
                    n_blades=model.n_blades)
    models = SampledModels(model, u)
    question = check_limit_cycle(models, LimitCycleBound(disturbance=0.01, bound=0.005,
                                                         coordinate="x"))
    failed = models.model(u.medians, failed=(0,), linear=False)
    assert "polynomial" in methods_for(model) and "polynomial" not in methods_for(failed)
    assert question.method == methods_for(failed)[0] == "hb"
    intact = SampledModels(model, Uncertainty(parameters={LAG: LogNormal.from_mean_cv(
        4067.5, 0.1)}, fields={LAG: "lag_damper"}))
    assert check_limit_cycle(intact, LimitCycleBound(disturbance=0.01, bound=0.005,
                                                     coordinate="x")).method == "polynomial"


def test_failures_alone_on_a_failed_rotor_evaluate_every_sample(tmp_path):
    """Only the lag-damper failures uncertain, on a rotor whose blades differ already
    (hammond1974_failed: blade 1 failed, unstable from 210 to 307 rpm): the validity mask
    had one entry (its size came from the continuous parameters, of which there are none),
    so only sample 0 was evaluated, the other 63 kept a NaN growth, were marked success and
    counted as stable: P(unstable at 250 rpm) = 1/64. Oracle: every sample has blade 1
    failed, and the nominal model grows at 250 rpm (floquet_max_real > 0), so P = 1."""
    path = tmp_path / "f.toml"
    path.write_text(open(shipped_model_path("hammond1974_failed")).read() +
                    "\n[uncertainty]\n[uncertainty.lag_damper_failure]\nprobability = 0.1\n")
    model = load_model(str(path))
    assert floquet_max_real(as_model(model), W250) > 0
    res = rel.reliability(model, read_uncertainty(str(path), model), [W250], samples=64,
                          sobol_samples=0, seed=0)
    assert res.success and np.all(np.isfinite(res.growth))
    assert res.probability[0] == 1.0 and res.anywhere.estimate == 1.0
    # the stability route is recorded (method is the sampling's): Floquet, blades differ
    assert res.stability_method == "floquet" and res.to_dict()["stability_method"] == "floquet"


def test_a_sample_that_is_no_model_is_failed_not_the_run(tmp_path):
    """A lag inertia drawn below S^2 / m (no real mass distribution) stopped the whole run
    with 'blade first_moment^2 must be <= mass * inertia' (exit 2), naming no sample: the
    interpolation's corners and the per-sample check skipped the blades' own check.
    docs/reliability.md: such samples are counted as failed and the rest answered. Oracle:
    the samples whose inertia is below S^2 / m are exactly the failed ones."""
    text = open(shipped_model_path("hammond1974")).read()
    path = tmp_path / "i.toml"
    path.write_text(text + '\n[uncertainty]\n[uncertainty.parameters]\n'
                    'lag_inertia_kg_m2 = {distribution = "uniform", low = 50, high = 2000}\n')
    model = load_model(str(path))
    res = rel.reliability(model, read_uncertainty(str(path), model), [W250], samples=64,
                          sobol_samples=0, seed=0)
    blade = as_model(model).rotor.blades[0]
    limit = blade.first_moment ** 2 / blade.mass
    bad = res.inputs["lag_inertia_kg_m2"] < limit
    assert bad.any() and not bad.all()
    failed = np.array([s is not Status.SUCCESS for s in res.sample_status])
    assert np.array_equal(failed, bad)
    assert res.status is Status.FAILED and "first_moment" in res.message


_TONGUE_UNCERTAINTY = """
[uncertainty]
samples = 64
seed = 1
[uncertainty.parameters]
nb = {distribution = "uniform", low = 0.02, high = 0.08}
n0 = {distribution = "uniform", low = 0.01, high = 0.04}
"""


@pytest.mark.parametrize("options, match", [
    ({"samples": 0}, "samples must be an integer >= 1, got 0"),
    ({"samples": -3}, "samples must be an integer >= 1, got -3"),
    ({"seed": -1}, r"seed must be an integer in \[0, 9223372036854775807\], got -1"),
    ({"seed": "a"}, r"seed must be an integer in \[0, 9223372036854775807\], got 'a'"),
    ({"threads": 0}, "threads must be an integer >= 1, got 0"),
    ({"uncertainty": {}}, r"uncertainty must be an Uncertainty \(from read_uncertainty\), "
                          r"got dict"),
    ({"limit_cycle": "bogus"}, "limit_cycle must be a LimitCycleBound .*, got str 'bogus'"),
])
def test_bad_options_are_refused_by_name(tmp_path, options, match):
    """A review, on tongue1984 with an [uncertainty] table: samples=0 ran the file's 64 (a
    '0 or default'), seed=-1 and seed="a" were numpy's errors, threads=0 was accepted, and
    an uncertainty that is a dict or a limit_cycle that is a string AttributeErrors.
    Oracle: the docstring's types and the file's own ranges (samples >= 1, seed >= 0)."""
    path = tmp_path / "t_unc.toml"
    with open(shipped_model_path("tongue1984"), encoding="utf-8") as f:
        path.write_text(f.read() + _TONGUE_UNCERTAINTY)
    model, u = load_model(path), read_uncertainty(path)
    args = {"uncertainty": u} | options
    with pytest.raises(ModelError, match=match):
        rel.reliability(model, args.pop("uncertainty"), [1.3, 1.5], **args)


def test_an_output_in_a_missing_folder_is_refused_not_created(tmp_path):
    """reliability(out='/nonexistent/dir/r.nc') created the missing folders (at the
    filesystem root in a review) without a word; the command line already refused them.
    Oracle: the folder still does not exist afterwards."""
    path = _write(tmp_path)
    model = load_model(path)
    out = tmp_path / "missing" / "deeper" / "r.nc"
    with pytest.raises(ModelError, match="does not exist"):
        rel.reliability(model, read_uncertainty(path, model), [W250], samples=16,
                        sobol_samples=0, seed=0, out=out)
    assert not (tmp_path / "missing").exists()
