"""The junction of the exact orbit branches, solved directly (:func:`exact_junction`).

Oracles:

* an independent method: pseudo-arclength continuation of the exact orbits
  from the left branch (:func:`branches_joined`, which knows nothing of the
  singular point) finds the branches joined at ``nb_exact - DELTA`` and
  separate at ``nb_exact + DELTA``;
* properties of a singular point: the smallest singular value of the shooting
  Jacobian ``[F_u F_omega]`` vanishes relative to the largest, and the monodromy,
  integrated afresh, has the multiplier 1 twice. (``F_u`` singular means that
  ``f(y0)``, the null vector of ``Phi - I``, is also in its range: a Jordan chain
  of the multiplier 1, Seydel, *Practical Bifurcation and Stability Analysis*,
  Sec. 7.4. The two computed multipliers then split by about the square root
  of the monodromy's error, 1e-6 here; a regular orbit on the branch has one.)
* the describing function as a neighbour: the exact junction lies 1.5-4 %
  below the DF's (measured: 2.6 % for tongue1984, 2.4 % for epsilon 0.04,
  nu0 0.25, n0 0.05; docs/periodic_orbits.md), at a speed and frequency within
  2 % of the DF's;
* a closed form for the generic solver: ``x^2 - (y - 1)^2 + (lam - 0.3)`` has
  its crossing at ``(0, 1)``, ``lam = 0.3``;
* the command line returns the library's numbers (same solver: wiring, keys).

Tolerances: the singular-value ratio and the multiplier gap are bounded far
above what converged Newton gives (1e-13, 1e-6) and far below a regular orbit's.
"""

import json

import numpy as np
import pytest

from groundres.cli import main
from groundres.io.reader import example
from groundres.model.ground import GroundModel
from groundres.model.paper_form import PaperForm
from groundres.numerics.shooting import variational_flow
from groundres.numerics.singular import singular_point
from groundres.status import Status
from groundres.timedomain.orbit_branches import branches_joined
from groundres.timedomain.orbit_junction import exact_junction
from groundres.timedomain.field import OrbitField
from groundres.timedomain.orbits import periodic_orbits

DELTA = 2e-4          # 0.6 % of nb~; the continuation tells the two sides apart at 1e-4
PAPER04 = PaperForm(epsilon=0.04, nu0=0.25, n0=0.05, nb=0.04)


def test_generic_solver_finds_the_crossing_of_a_hyperbola():
    def fun(x, lam):
        g = x[0] ** 2 - (x[1] - 1) ** 2 + (lam - 0.3) + 0.2 * x[0] ** 3
        return np.array([g]), np.array([[2 * x[0] + 0.6 * x[0] ** 2, -2 * (x[1] - 1)]])

    res = singular_point(fun, [0.2, 1.15], 0.25)
    assert res.success and res.status is Status.CONVERGED
    assert np.allclose(res.x, [0.0, 1.0], atol=1e-9) and res.lam == pytest.approx(0.3, abs=1e-9)
    assert abs(abs(res.psi[0]) - 1) < 1e-12 and res.singular_values[-1] < 1e-9


def _joined(paper, nb, lo, hi):
    return branches_joined(GroundModel.from_paper(paper.with_(nb=nb)), lo, hi)


@pytest.fixture(scope="module")
def tongue():
    model = example("tongue1984").paper
    return model, exact_junction(example("tongue1984"))


@pytest.fixture(scope="module")
def paper04():
    return PAPER04, exact_junction(PAPER04)


def test_continuation_joined_below_separate_above(tongue):
    model, jn = tongue
    assert jn.success and jn.status is Status.CONVERGED, jn.message
    assert _joined(model, jn.nb - DELTA, 1.8, 3.0)
    assert not _joined(model, jn.nb + DELTA, 1.8, 3.0)


def test_singular_jacobian_and_double_unit_multiplier(tongue):
    model, jn = tongue
    s = jn.singular_values
    assert s[-1] < 1e-9 * s[0] and s[-2] > 1e-2 * s[0]
    fld = OrbitField(GroundModel.from_paper(model.with_(nb=jn.nb)), "paper")
    res = variational_flow(fld.fun, fld.jac, fld.dfdp)(jn.y0, jn.period, jn.omega)
    assert np.abs(res.y_end - jn.y0).max() < 1e-8 * np.abs(jn.y0).max()
    mu = np.linalg.eigvals(res.monodromy)
    assert np.sum(np.abs(mu - 1.0) < 1e-4) == 2
    assert jn.unit_multiplier_gap < 1e-4
    assert np.abs(jn.multipliers[1:]).max() < 0.9          # the others decay
    # a regular orbit of the joined branch (lower nb~, same speed) has one unit multiplier
    regular = max(periodic_orbits(GroundModel.from_paper(model.with_(nb=0.9 * jn.nb)),
                                  jn.omega).orbits, key=lambda o: o.amplitude)
    assert regular.success and np.abs(regular.multipliers - 1.0).min() > 1e-2


@pytest.mark.parametrize("case", ["tongue", "paper04"])
def test_exact_junction_below_the_describing_function(case, request):
    _, jn = request.getfixturevalue(case)
    assert jn.success
    assert 0.015 < (jn.df_nb - jn.nb) / jn.df_nb < 0.04
    assert abs(jn.omega / jn.df_omega - 1) < 0.02
    assert abs(jn.frequency / jn.df_frequency - 1) < 0.02
    assert abs(jn.amplitude / jn.df_amplitude - 1) < 0.05
    assert jn.max_abs_x >= jn.amplitude
    assert jn.period == pytest.approx(2 * np.pi / jn.frequency, rel=1e-12)


def test_issue9_case_finishes_and_agrees_with_continuation(paper04):
    model, jn = paper04
    assert jn.success and jn.iterations < 15
    assert _joined(model, jn.nb - DELTA, 1.8, 3.0)
    assert not _joined(model, jn.nb + DELTA, 1.8, 3.0)


def test_cli_exact_json_matches_the_library(paper04, capsys):
    """The command's exact junction is the library's (seeded as the command seeds it), and
    its output names the method of its keys and fits its schema: ``--exact`` said only
    ``method: polynomial`` (true of nb_critical, which the polynomial curve still gives)
    and nothing of the exact_* keys' route, and its output failed the schema (exact_*
    undescribed). Oracles: the library's exact_junction, the schema file (moved here from
    tests/cli/test_critical.py in s39: one run of the command for both)."""
    import pathlib

    import jsonschema
    from referencing import Registry, Resource

    _, jn = paper04
    rc = main(["critical", "--epsilon", "0.04", "--nu0", "0.25", "--n0", "0.05", "--exact",
               "--json"])
    out, err = capsys.readouterr()
    assert rc == 0 and err == ""
    data = json.loads(out)
    assert data["exact_success"] is True and data["exact_message"] == jn.message
    for key, value in (("exact_nb_critical", jn.nb), ("exact_omega", jn.omega),
                       ("exact_frequency", jn.frequency), ("exact_amplitude", jn.amplitude),
                       ("exact_max_abs_x", jn.max_abs_x)):
        assert data[key] == pytest.approx(value, rel=1e-9), key
    assert data["nb_critical"] == pytest.approx(jn.df_nb, rel=1e-12)
    assert data["method"] == "polynomial" and data["exact_method"] == "shooting"
    schemas = pathlib.Path(__file__).parents[2] / "docs" / "schemas"
    docs = [json.loads(p.read_text()) for p in schemas.glob("*.json")]
    registry = Registry().with_resources([(d["$id"], Resource.from_contents(d)) for d in docs])
    schema = json.loads((schemas / "critical.json").read_text())
    jsonschema.Draft202012Validator(schema, registry=registry).validate(data)
    del data["exact_method"]                  # the old output: exact keys with no route
    with pytest.raises(jsonschema.ValidationError, match="exact_method"):
        jsonschema.Draft202012Validator(schema, registry=registry).validate(data)


def test_cli_exact_failure_is_exit_3_with_json(capsys):
    rc = main(["critical", "--epsilon", "0.04", "--nu0", "1.2", "--exact", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert rc == 3 and data["exact_success"] is False and data["exact_nb_critical"] is None


@pytest.mark.parametrize("argv,fragment", [
    (["--damper", "linear:c=1"], "--exact needs the paper's quadratic gear damper"),
    (["--blade-damping", "0.1,0.1,0.2,0.1"], "--exact needs identical blades"),
    (["--epsilon", "1.5"], "epsilon must be in (0, 1), got 1.5"),
    (["--n0", "x"], "n0 must be a real number"),
])
def test_cli_bad_input_exit_2(capsys, argv, fragment):
    base = {"--epsilon": "0.04", "--nu0": "0.25", "--n0": "0.05"}
    for opt, val in zip(argv[::2], argv[1::2]):
        base[opt] = val
    rc = main(["critical", *[t for kv in base.items() for t in kv], "--exact", "--json"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    assert fragment in err and err.count("\n") == 1
