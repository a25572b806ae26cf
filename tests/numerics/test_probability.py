"""Distributions, sampling, probability estimates and Sobol' indices on closed-form answers.

Oracles (none computed by the code under test):

* exceedance of a normal: ``P(X > mu + 1.5 sigma) = 1 - Phi(1.5)`` from ``math.erfc``;
  the QMC error is bounded by ``1 / n`` for every seed (the first coordinate of
  scrambled Sobol' points is a (0, m, 1)-net: each interval ``[k/n, (k+1)/n)`` holds
  one point, so the count in ``[c, 1)`` is ``floor`` or ``ceil`` of ``n (1 - c)``);
  the MC error is binomial, so QMC beats MC by a wide margin over ten seeds;
* a sum of two independent normals is normal (closed-form probability) for RQMC;
* the exact coverage of a binomial interval, ``sum_k pmf(k) [p in CI(k)]``: >= the
  level for Clopper-Pearson (a theorem), near it for Wilson; and the observed
  coverage over 200 independent MC replications;
* Ishigami's function: S1 and ST from the closed-form partial variances
  (Ishigami & Homma 1990; Sobol' & Levitan 1999), tolerance three times the
  reported 95 % bootstrap half-widths (about six standard errors);
* additive models ``y = sum a_i x_i``: S1 = ST = ``a_i^2 Var(x_i) / sum``, with the
  variances in closed form (normal, uniform, lognormal, truncated normal, Bernoulli);
* ``ppf`` round trips against scipy.stats distributions built here from the
  parameters, and means against closed forms;
* the other spellings (a lognormal by its own mean and std, ``truncated`` /
  ``truncnormal``): the moments of 2**14 QMC samples against the moments asked for
  (std to 1 %, mean to 0.2 %), and scipy's ``lognorm`` built here from the mean and
  std by the closed form ``sigma^2 = ln(1 + cv^2)``;
* the convergence table of a 2-D indicator with failed points: each column against
  :func:`probability` on the valid points among the first m, computed here.
"""

import math
import re
import warnings

import numpy as np
import pytest
from scipy import stats

from groundres.errors import ModelError
from groundres.numerics.distributions import (
    Bernoulli, Distribution, LogNormal, Normal, TruncatedNormal, Uniform, distribution_from_dict,
)
from groundres.numerics.probability import (
    Convergence, ProbabilityEstimate, RQMCEstimate, convergence, probability, probability_rqmc,
)
from groundres.numerics.sampling import Sample, sample
from groundres.numerics.sobol import SobolIndices, sobol_indices
from groundres.status import Status


def phi(x):
    return math.exp(-0.5 * x * x) / math.sqrt(2.0 * math.pi)


def Phi(x):
    return 0.5 * math.erfc(-x / math.sqrt(2.0))


MU, SIGMA = 1.0, 0.2
P_EXCEED = 1.0 - Phi(1.5)      # P(X > mu + 1.5 sigma) = 0.0668072...
THRESHOLD = MU + 1.5 * SIGMA
SEEDS = range(10)


# ---------------------------------------------------------------------------------------
# (a) exceedance probability: MC and QMC, within the interval; QMC error << MC error
# ---------------------------------------------------------------------------------------

def test_exceedance_probability_by_mc_and_qmc():
    n = 4096
    dists = {"x": Normal(MU, SIGMA)}
    err = {"mc": [], "qmc": []}
    inside = {"mc": 0, "qmc": 0}
    for method in ("mc", "qmc"):
        for seed in SEEDS:
            est = probability(sample(dists, n, method, seed=seed)["x"] > THRESHOLD)
            assert isinstance(est, ProbabilityEstimate) and est.n == n
            err[method].append(est.estimate - P_EXCEED)
            inside[method] += est.contains(P_EXCEED)
    # QMC: the (0, m, 1)-net bound, for every seed
    assert max(abs(e) for e in err["qmc"]) < 1.0 / n
    assert inside["qmc"] == len(SEEDS)
    # MC: each 95 % interval covers with probability ~0.95; 8 of 10 fails with ~1 % chance
    assert inside["mc"] >= 8
    rms = {m: math.sqrt(np.mean(np.square(e))) for m, e in err.items()}
    # binomial sd of the MC error is 0.0039; the QMC one is below 1/n = 0.00024
    assert rms["qmc"] < rms["mc"] / 4.0


def test_rqmc_interval_on_a_sum_of_normals():
    """P(X1 + X2 > c) for independent normals: X1 + X2 ~ N(m1 + m2, s1^2 + s2^2)."""
    dists = {"x1": Normal(1.0, 0.2), "x2": Normal(-0.5, 0.3)}
    c = 0.5 + 1.8 * math.hypot(0.2, 0.3)
    p = 1.0 - Phi(1.8)
    n, repeats = 4096, 16
    covered = 0
    for seed in SEEDS:
        res = probability_rqmc(lambda s: s["x1"] + s["x2"] > c, dists, n, repeats, seed=seed)
        assert isinstance(res, RQMCEstimate)
        assert res.repeat_estimates.shape == (repeats,)
        assert res.estimate == pytest.approx(res.repeat_estimates.mean(), abs=1e-15)
        covered += res.contains(p)
        # the RQMC interval is far narrower than the binomial one on the same points
        # (asymptotically by n^(1/4) * z / t ~ 7; over 200 seeds the ratio was >= 2.9)
        assert res.half_width < res.pooled.half_width / 2.0
        assert res.pooled.n == n * repeats and res.pooled.contains(p)
    assert covered >= 8
    again = probability_rqmc(lambda s: s["x1"] + s["x2"] > c, dists, n, repeats, seed=3)
    first = probability_rqmc(lambda s: s["x1"] + s["x2"] > c, dists, n, repeats, seed=3)
    assert np.array_equal(again.repeat_estimates, first.repeat_estimates)


# ---------------------------------------------------------------------------------------
# (b) coverage of the binomial intervals
# ---------------------------------------------------------------------------------------

def test_interval_coverage_over_independent_mc_replications():
    n, reps = 100, 200
    dists = {"x": Normal(MU, SIGMA)}
    covered = {"wilson": 0, "clopper-pearson": 0}
    for rep in range(reps):
        ind = sample(dists, n, "mc", seed=10_000 + rep)["x"] > THRESHOLD
        for interval in covered:
            covered[interval] += probability(ind, 0.95, interval).contains(P_EXCEED)
    for interval, k in covered.items():
        assert 0.90 <= k / reps <= 0.99, (interval, k)


@pytest.mark.parametrize("n", [20, 50, 100, 400])
@pytest.mark.parametrize("p", [0.01, P_EXCEED, 0.3, 0.5])
def test_exact_coverage_of_the_binomial_intervals(n, p):
    """sum_k Binom(k; n, p) [p in CI(k)]: Clopper-Pearson >= 95 % (theorem), Wilson near 95 %."""
    pmf = stats.binom.pmf(np.arange(n + 1), n, p)
    for interval in ("wilson", "clopper-pearson"):
        cover = sum(pmf[k] for k in range(n + 1)
                    if probability(np.arange(n) < k, 0.95, interval).contains(p))
        if interval == "clopper-pearson":
            assert cover >= 0.95 - 1e-12
        else:
            assert 0.90 <= cover <= 0.99
    # Clopper-Pearson contains Wilson's point estimate and is the wider of the two
    w = probability(np.arange(n) < n // 3, 0.95, "wilson")
    cp = probability(np.arange(n) < n // 3, 0.95, "clopper-pearson")
    assert cp.low <= w.estimate <= cp.high and cp.half_width >= w.half_width * 0.99


def test_interval_ends_and_degenerate_counts():
    none = probability(np.zeros(30, bool))
    assert none.estimate == 0.0 and none.low == 0.0 and 0.0 < none.high < 0.15
    # the rule of three: the 95 % Clopper-Pearson upper bound for 0 of n is ~3/n
    cp = probability(np.zeros(300, bool), interval="clopper-pearson")
    assert cp.high == pytest.approx(1.0 - 0.025 ** (1 / 300), rel=1e-9)
    assert 2.9 / 300 < cp.high < 3.8 / 300
    alls = probability(np.ones(30, bool), interval="clopper-pearson")
    assert alls.high == 1.0 and alls.low == pytest.approx(0.025 ** (1 / 30), rel=1e-9)
    assert probability([0, 1, 1, 0]).estimate == 0.5


def test_convergence_table():
    ind = sample({"x": Normal(MU, SIGMA)}, 5000, "mc", seed=4)["x"] > THRESHOLD
    conv = convergence(ind)
    assert isinstance(conv, Convergence)
    assert conv.sizes.tolist() == [16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 5000]
    for m, e, lo, hi in zip(conv.sizes, conv.estimates, conv.low, conv.high):
        ref = probability(ind[:m])
        assert (e, lo, hi) == (ref.estimate, ref.low, ref.high)
    widths = conv.high - conv.low
    assert widths[-1] < widths[0] / 5
    assert conv.rows()[-1]["n"] == 5000
    assert np.array_equal(conv.half_width, 0.5 * (conv.high - conv.low))
    custom = convergence(ind, sizes=[10, 100, 1000], interval="clopper-pearson")
    assert custom.sizes.tolist() == [10, 100, 1000]
    with pytest.raises(ModelError, match="sizes"):
        convergence(ind, sizes=[100, 10])
    with pytest.raises(ModelError, match="sizes"):
        convergence(ind, sizes=[10, 6000])


# ---------------------------------------------------------------------------------------
# (c) Ishigami, (d) additive models: Sobol' indices against closed forms
# ---------------------------------------------------------------------------------------

def ishigami_indices(a, b):
    """S1 and ST of sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi), in closed form."""
    pi4 = math.pi ** 4
    v1 = 0.5 * (1.0 + b * pi4 / 5.0) ** 2
    v2 = a * a / 8.0
    v13 = b * b * math.pi ** 8 * (1.0 / 18.0 - 1.0 / 50.0)
    v = a * a / 8.0 + b * pi4 / 5.0 + b * b * math.pi ** 8 / 18.0 + 0.5
    assert v == pytest.approx(v1 + v2 + v13, rel=1e-12)   # the decomposition is complete
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def test_sobol_indices_of_the_ishigami_function():
    a, b = 7.0, 0.1
    s1, st = ishigami_indices(a, b)
    assert s1 == pytest.approx([0.3139, 0.4424, 0.0], abs=1e-4)   # the published values
    assert st == pytest.approx([0.5576, 0.4424, 0.2437], abs=1e-4)

    def ishigami(x):
        return (np.sin(x["x1"]) + a * np.sin(x["x2"]) ** 2
                + b * x["x3"] ** 4 * np.sin(x["x1"]))

    u = Uniform(-math.pi, math.pi)
    res = sobol_indices(ishigami, {"x1": u, "x2": u, "x3": u}, 2 ** 13, seed=11)
    assert isinstance(res, SobolIndices) and res.success and res.status is Status.SUCCESS
    assert res.names == ("x1", "x2", "x3") and res.n_evaluations == 2 ** 13 * 5
    # the intervals are informative, and the error is within three 95 % half-widths
    assert res.S1_conf.max() < 0.05 and res.ST_conf.max() < 0.05
    assert np.all(np.abs(res.S1 - s1) <= 3.0 * res.S1_conf)
    assert np.all(np.abs(res.ST - st) <= 3.0 * res.ST_conf)
    assert res.variance == pytest.approx(ishigami_variance(a, b), rel=0.02)
    assert res.S2 is None
    again = sobol_indices(ishigami, {"x1": u, "x2": u, "x3": u}, 2 ** 13, seed=11)
    assert np.array_equal(again.S1, res.S1) and np.array_equal(again.ST_conf, res.ST_conf)


def ishigami_variance(a, b):
    return a * a / 8.0 + b * math.pi ** 4 / 5.0 + b * b * math.pi ** 8 / 18.0 + 0.5


def test_sobol_indices_of_a_linear_model_with_normal_inputs():
    a = np.array([1.0, -2.0, 0.5, 3.0])
    s = np.array([0.3, 0.1, 1.0, 0.05])
    dists = {f"x{i}": Normal(float(10 * i), float(si)) for i, si in enumerate(s)}
    exact = a ** 2 * s ** 2 / np.sum(a ** 2 * s ** 2)

    def linear(x):
        return sum(ai * x[f"x{i}"] for i, ai in enumerate(a))

    res = sobol_indices(linear, dists, 2 ** 12, seed=5)
    assert np.all(np.abs(res.S1 - exact) <= 3.0 * res.S1_conf + 1e-3)
    assert np.all(np.abs(res.ST - exact) <= 3.0 * res.ST_conf + 1e-3)
    assert res.variance == pytest.approx(np.sum(a ** 2 * s ** 2), rel=0.02)
    assert [r["name"] for r in res.rows()] == list(dists)


def test_sobol_indices_of_an_additive_model_with_every_distribution():
    """S1 = ST = a_i^2 Var(x_i) / sum, each variance in closed form: any distribution works."""
    lo, hi = 0.2, 1.4
    m, ls = 2.0, 0.25
    tm, ts, tlo, thi = 0.5, 1.0, 0.0, 2.0
    p = 0.3
    al, be = (tlo - tm) / ts, (thi - tm) / ts
    z = Phi(be) - Phi(al)
    var_trunc = ts ** 2 * (1.0 + (al * phi(al) - be * phi(be)) / z
                           - ((phi(al) - phi(be)) / z) ** 2)
    dists = {"u": Uniform(lo, hi), "ln": LogNormal(m, ls),
             "tn": TruncatedNormal(tm, ts, tlo, thi), "b": {"dist": "bernoulli", "p": p}}
    var = np.array([(hi - lo) ** 2 / 12.0,
                    (math.exp(ls ** 2) - 1.0) * math.exp(2.0 * math.log(m) + ls ** 2),
                    var_trunc, p * (1.0 - p)])
    a = np.array([2.0, 1.0, -1.5, 1.2])
    exact = a ** 2 * var / np.sum(a ** 2 * var)

    def additive(x):
        return a[0] * x["u"] + a[1] * x["ln"] + a[2] * x["tn"] + a[3] * x["b"]

    res = sobol_indices(additive, dists, 2 ** 12, seed=8, calc_second_order=True)
    assert res.success and res.n_evaluations == 2 ** 12 * 10
    assert np.all(np.abs(res.S1 - exact) <= 3.0 * res.S1_conf + 1e-3)
    assert np.all(np.abs(res.ST - exact) <= 3.0 * res.ST_conf + 1e-3)
    # no interactions in an additive model
    iu = np.triu_indices(4, 1)
    assert np.all(np.abs(res.S2[iu]) <= 3.0 * res.S2_conf[iu] + 1e-3)
    assert res.variance == pytest.approx(np.sum(a ** 2 * var), rel=0.03)


def test_sobol_indices_degenerate_outputs_and_bad_function():
    dists = {"x": Normal(0.0, 1.0), "y": Uniform(0.0, 1.0)}
    const = sobol_indices(lambda x: np.zeros_like(x["x"]), dists, 64, seed=1)
    assert not const.success and const.status is Status.NOT_APPLICABLE
    assert np.isnan(const.S1).all()
    nan = sobol_indices(lambda x: np.where(x["y"] > 0.9, np.nan, x["x"]), dists, 64, seed=1)
    assert nan.status is Status.FAILED and "not finite" in nan.message
    with pytest.raises(ModelError, match="one value per point"):
        sobol_indices(lambda x: np.ones(3), dists, 64, seed=1)
    with pytest.warns(UserWarning, match="power of two"):
        sobol_indices(lambda x: x["x"] + x["y"], dists, 100, seed=1)
    assert sobol_indices(lambda x: x["x"] + x["y"], dists, 64, seed=1).to_dict()["status"] \
        == "success"


# ---------------------------------------------------------------------------------------
# sampling
# ---------------------------------------------------------------------------------------

def test_sample_is_reproducible_readonly_and_warns_off_powers_of_two():
    dists = {"k": Normal(1.0, 0.1), "c": {"dist": "uniform", "low": 0.5, "high": 2.0}}
    for method in ("qmc", "mc"):
        s1 = sample(dists, 256, method, seed=7)
        s2 = sample(dists, 256, method, seed=7)
        s3 = sample(dists, 256, method, seed=8)
        assert isinstance(s1, Sample) and set(s1) == {"k", "c"} and s1.n == 256
        assert np.array_equal(s1["k"], s2["k"]) and np.array_equal(s1.unit, s2.unit)
        assert not np.array_equal(s1["k"], s3["k"])
        assert s1["c"].min() >= 0.5 and s1["c"].max() <= 2.0
        assert s1.unit.shape == (256, 2)
        assert [v.shape for v in s1.values()] == [(256,), (256,)]   # the Mapping API
        assert np.array_equal(s1.as_dict()["k"], dists["k"].ppf(s1.unit[:, 0]))
        with pytest.raises(ValueError):
            s1["k"][0] = 0.0
    with pytest.warns(UserWarning, match="power of two"):
        sample(dists, 100, "qmc", seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sample(dists, 100, "mc", seed=1)
        sample(dists, 128, "qmc", seed=1)
    # QMC is balanced: each of the 2^m strata of each coordinate holds one point
    u = sample(dists, 512, "qmc", seed=3).unit
    for j in range(2):
        assert np.array_equal(np.sort(np.floor(u[:, j] * 512)), np.arange(512))


def test_sample_moments_match_closed_form_means():
    lo, hi = -1.0, 3.0
    m, ls = 1.5, 0.3
    tm, ts, tlo = 1.0, 0.5, 0.8
    p = 0.2
    al = (tlo - tm) / ts
    dists = {"n": Normal(2.0, 0.5), "u": Uniform(lo, hi), "ln": LogNormal(m, ls),
             "tn": TruncatedNormal(tm, ts, low=tlo), "b": Bernoulli(p)}
    exact = {"n": 2.0, "u": 0.5 * (lo + hi), "ln": m * math.exp(ls ** 2 / 2.0),
             "tn": tm + ts * phi(al) / (1.0 - Phi(al)), "b": p}
    s = sample(dists, 2 ** 14, "qmc", seed=2)
    for name, d in dists.items():
        assert d.mean == pytest.approx(exact[name], rel=1e-10)
        # QMC sample means of smooth integrands are accurate far beyond 1/sqrt(n) = 0.8 %
        assert s[name].mean() == pytest.approx(exact[name], rel=2e-3, abs=1e-4)


# ---------------------------------------------------------------------------------------
# (e) bad input
# ---------------------------------------------------------------------------------------

WHERE = "model.toml [uncertain.lag_damper]"


@pytest.mark.parametrize("d, key", [
    ({"dist": "normal", "mean": 1.0, "std": -1}, "std"),
    ({"dist": "normal", "mean": 1.0, "std": 0.0}, "std"),
    ({"dist": "normal", "mean": float("nan"), "std": 1.0}, "mean"),
    ({"dist": "normal", "mean": "one", "std": 1.0}, "mean"),
    ({"dist": "normal", "mean": 1.0}, "std"),
    ({"dist": "normal", "mean": 1.0, "std": 0.1, "sd": 0.1}, "sd"),
    ({"dist": "uniform", "low": 2.0, "high": 1.0}, "high"),
    ({"dist": "uniform", "low": float("-inf"), "high": 1.0}, "low"),
    ({"dist": "uniform", "high": 1.0}, "low"),
    ({"dist": "lognormal", "median": 0.0, "log_std": 0.1}, "median"),
    ({"dist": "lognormal", "median": 1.0, "log_std": -0.1}, "log_std"),
    ({"dist": "lognormal", "mean": 1.0, "log_std": 0.1}, "mean"),
    ({"dist": "truncnorm", "mean": 1.0, "std": 0.0, "low": 0.0}, "std"),
    ({"dist": "truncnorm", "mean": 1.0, "std": 0.1, "low": 2.0, "high": 1.0}, "high"),
    ({"dist": "truncnorm", "mean": 1.0, "std": 0.1, "low": float("nan")}, "low"),
    ({"dist": "truncnorm", "std": 0.1}, "mean"),
    ({"dist": "bernoulli", "p": 1.5}, "p"),
    ({"dist": "bernoulli", "p": -0.01}, "p"),
    ({"dist": "bernoulli", "p": True}, "p"),
    ({"dist": "gamma", "shape": 2.0}, "dist"),
    ({"mean": 1.0, "std": 0.1}, "dist"),
])
def test_bad_distribution_dicts_name_where_and_the_key(d, key):
    with pytest.raises(ModelError) as info:
        distribution_from_dict(d, where=WHERE)
    msg = str(info.value)
    assert msg.startswith(WHERE + ": ") and key in msg


def test_bad_input_messages_name_value_and_range():
    with pytest.raises(ModelError) as info:
        distribution_from_dict({"dist": "normal", "mean": 1.0, "std": -1}, where=WHERE)
    assert str(info.value) == f"{WHERE}: std must be in (0, inf), got -1"
    with pytest.raises(ModelError, match=re.escape(WHERE + ": must be a table")):
        distribution_from_dict([1, 2], where=WHERE)
    with pytest.raises(ModelError, match="p must be in"):
        Bernoulli(2.0)
    with pytest.raises(ModelError, match="std"):
        TruncatedNormal(0.0, -1.0)
    with pytest.raises(ModelError, match="u must be in"):
        Normal(0.0, 1.0).ppf([0.5, 1.2])
    with pytest.raises(ModelError, match="method"):
        sample({"x": Normal(0, 1)}, 8, "lhs")
    with pytest.raises(ModelError, match="n must be"):
        sample({"x": Normal(0, 1)}, 0)
    with pytest.raises(ModelError, match="distributions"):
        sample({}, 8)
    with pytest.raises(ModelError, match="distributions\\['x'\\]: std"):
        sample({"x": {"dist": "normal", "mean": 0.0, "std": 0.0}}, 8)
    with pytest.raises(ModelError, match="indicator"):
        probability([0.0, 0.5, 1.0])
    with pytest.raises(ModelError, match="indicator"):
        probability(np.zeros((2, 2), bool))
    with pytest.raises(ModelError, match="confidence"):
        probability([True, False], confidence=1.0)
    with pytest.raises(ModelError, match="interval"):
        probability([True, False], interval="wald")
    with pytest.raises(ModelError, match="repeats"):
        probability_rqmc(lambda s: s["x"] > 0, {"x": Normal(0, 1)}, 8, repeats=1)
    with pytest.raises(ModelError, match="one value per point"):
        probability_rqmc(lambda s: np.ones(3, bool), {"x": Normal(0, 1)}, 8, repeats=2)


# ---------------------------------------------------------------------------------------
# (f) ppf round trips, dict round trips
# ---------------------------------------------------------------------------------------

CONTINUOUS = [
    (Normal(1.0, 0.2), stats.norm(loc=1.0, scale=0.2)),
    (Uniform(-2.0, 5.0), stats.uniform(loc=-2.0, scale=7.0)),
    (LogNormal(3.0, 0.4), stats.lognorm(s=0.4, scale=3.0)),
    (TruncatedNormal(1.0, 0.5, 0.2, 2.5), stats.truncnorm(-1.6, 3.0, loc=1.0, scale=0.5)),
    (TruncatedNormal(0.0, 1.0, low=0.5), stats.truncnorm(0.5, np.inf, loc=0.0, scale=1.0)),
]


@pytest.mark.parametrize("dist, ref", CONTINUOUS, ids=lambda x: getattr(x, "kind", ""))
def test_ppf_round_trip_against_scipy_cdf(dist, ref):
    u = np.linspace(1e-6, 1.0 - 1e-6, 401)
    x = dist.ppf(u)
    assert np.allclose(ref.cdf(x), u, rtol=0, atol=1e-10)
    assert np.all(np.diff(x) > 0)
    lo, hi = dist.bounds
    assert (dist.ppf(0.0), dist.ppf(1.0)) == pytest.approx((lo, hi))
    assert isinstance(dist.ppf(0.3), float)
    assert dist.cdf(x[200]) == pytest.approx(0.5, abs=1e-10)


@pytest.mark.parametrize("p", [0.0, 0.01, 0.5, 1.0])
def test_bernoulli_ppf_against_scipy_cdf(p):
    d = Bernoulli(p)
    ref = stats.bernoulli(p)
    u = np.linspace(0.0, 1.0, 1001)
    x = d.ppf(u)
    assert set(np.unique(x)) <= {0.0, 1.0}
    # the generalised inverse: the smallest k with cdf(k) >= u
    assert np.all(ref.cdf(x) >= u - 1e-15)
    assert np.all((x == 0) | (ref.cdf(x - 1) < u))
    assert np.array_equal(x == 1.0, u > 1.0 - p)
    inner = (u > 0) & (u < 1)   # scipy's ppf has its own conventions at u = 0 and 1
    assert np.array_equal(x[inner], ref.ppf(u[inner]))
    assert d.bounds == (0.0, 1.0) and d.mean == p and d.variance == pytest.approx(p * (1 - p))


def test_lognormal_from_mean_and_cv():
    d = LogNormal.from_mean_cv(2.0, 0.3)
    assert d.mean == pytest.approx(2.0, rel=1e-12)
    assert math.sqrt(d.variance) / d.mean == pytest.approx(0.3, rel=1e-12)
    with pytest.raises(ModelError, match="cv"):
        LogNormal.from_mean_cv(2.0, 0.0)


@pytest.mark.parametrize("dist", [Normal(1.0, 0.2), Uniform(-2.0, 5.0), LogNormal(3.0, 0.4),
                                  TruncatedNormal(1.0, 0.5, 0.2, 2.5),
                                  TruncatedNormal(1.0, 0.5, low=0.0), Bernoulli(0.05)],
                         ids=lambda d: d.kind)
def test_dict_round_trip(dist):
    d = dist.to_dict()
    assert d["dist"] == dist.kind
    assert all(math.isfinite(v) for k, v in d.items() if k != "dist")
    back = distribution_from_dict(d)
    assert back == dist and isinstance(back, Distribution)


def test_truncnorm_dict_keys_are_the_parent_mean_and_std():
    d = distribution_from_dict({"dist": "truncnorm", "mean": 1.0, "std": 0.3, "low": 0.0})
    assert d == TruncatedNormal(mu=1.0, sigma=0.3, low=0.0, high=math.inf)
    assert d.bounds == (0.0, math.inf) and d.mean > 1.0



def test_convergence_per_column_counts_only_the_valid_points():
    rng = np.random.default_rng(7)
    ind = rng.random((300, 3)) < [0.1, 0.5, 0.9]
    valid = rng.random((300, 3)) > 0.2
    valid[:40, 2] = False                         # column 2: nothing valid in the first 32
    conv = convergence(ind, valid=valid, interval="clopper-pearson")
    assert conv.sizes.tolist() == [16, 32, 64, 128, 256, 300]
    assert conv.estimates.shape == (6, 3)
    for i, m in enumerate(conv.sizes):
        for j in range(3):
            ok = valid[:m, j]
            assert conv.counts[i, j] == ok.sum()
            if not ok.any():
                assert np.isnan(conv.estimates[i, j]) and np.isnan(conv.low[i, j])
                continue
            ref = probability(ind[:m, j][ok], interval="clopper-pearson")
            assert (conv.estimates[i, j], conv.low[i, j], conv.high[i, j]) == \
                (ref.estimate, ref.low, ref.high)
    col = conv.column(1)
    assert col.estimates.shape == (6,) and col.rows()[-1]["n"] == 300
    with pytest.raises(ModelError, match="valid"):
        convergence(ind, valid=valid[:10])


@pytest.mark.parametrize("spelling", ["truncnorm", "truncated", "truncnormal",
                                      "truncated_normal"])
def test_truncated_normal_spellings_are_one_distribution(spelling):
    d = distribution_from_dict({"dist": spelling, "mean": 1.0, "std": 0.3, "low": 0.5})
    ref = stats.truncnorm((0.5 - 1.0) / 0.3, math.inf, loc=1.0, scale=0.3)
    assert d == TruncatedNormal(1.0, 0.3, low=0.5) and d.to_dict()["dist"] == "truncnorm"
    x = sample({"x": d}, 2 ** 14, "qmc", seed=1)["x"]
    assert x.min() >= 0.5
    assert x.mean() == pytest.approx(ref.mean(), rel=2e-3)
    assert x.std() == pytest.approx(ref.std(), rel=1e-2)


def test_lognormal_by_its_own_mean_and_std_has_those_moments():
    mean, std = 3000.0, 900.0
    d = distribution_from_dict({"dist": "lognormal", "mean": mean, "std": std})
    s2 = math.log1p((std / mean) ** 2)                # closed form, not from_mean_cv
    ref = stats.lognorm(s=math.sqrt(s2), scale=mean * math.exp(-s2 / 2.0))
    assert (ref.mean(), ref.std()) == pytest.approx((mean, std), rel=1e-12)
    assert d.median == pytest.approx(ref.median(), rel=1e-12)
    assert d.mean == pytest.approx(mean, rel=1e-12)
    assert math.sqrt(d.variance) == pytest.approx(std, rel=1e-12)
    x = sample({"x": d}, 2 ** 14, "qmc", seed=4)["x"]
    assert x.mean() == pytest.approx(mean, rel=2e-3)
    assert x.std() == pytest.approx(std, rel=1e-2)
    assert distribution_from_dict(d.to_dict()) == d     # stored as median and log_std


@pytest.mark.parametrize("d, words", [
    ({"dist": "lognormal", "mean": 3.0, "log_std": 0.2}, ["mean = 3.0", "log_std = 0.2", "mix"]),
    ({"dist": "lognormal", "median": 3.0, "std": 0.2}, ["median = 3.0", "std = 0.2", "mix"]),
    ({"dist": "lognormal", "median": 3.0, "log_std": 0.2, "mean": 3.1}, ["mean = 3.1"]),
    ({"dist": "lognormal", "mean": 3.0}, ["'std'"]),
    ({"dist": "lognormal", "mean": -3.0, "std": 1.0}, ["mean must be in (0, inf), got -3"]),
    ({"dist": "lognormal", "mean": 3.0, "std": 0.0}, ["std must be in (0, inf), got 0"]),
    ({"dist": "truncate", "mean": 3.0, "std": 1.0}, ["'truncate'", "'truncated'"]),
])
def test_ambiguous_or_bad_spellings_are_refused_in_one_line(d, words):
    with pytest.raises(ModelError) as info:
        distribution_from_dict(d, where=WHERE)
    msg = str(info.value)
    assert msg.startswith(WHERE + ": ") and "\n" not in msg
    for word in words:
        assert word in msg
