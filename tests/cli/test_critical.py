"""``groundres critical``.

Oracles: the JSON equals the library's :func:`branch_junction` (same
solver, checks the wiring and the key names of issue 3); the junction speed
and frequency make lco's polynomial singular (independent construction, see
test_junction); n0 changes nothing but the amplitude (the paper's Fig. 13
claim); bad input gives exit status 2 and one line on stderr, nothing on stdout; the
``--exact`` output against docs/schemas/critical.json (written from the documentation).
"""

import json

import numpy as np
import pytest
from numpy.polynomial import polynomial as P


from groundres.cli import main
from groundres.nonlinear.junction import branch_junction
from groundres.nonlinear.polynomial import frequency_polynomial
from groundres.model.paper_form import PaperForm


def _run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_json_output_and_n0_independence(capsys):
    rc, out, err = _run(capsys, "critical", "--epsilon", "0.2", "--nu0", "0.3", "--json")
    assert rc == 0 and err == ""
    data = json.loads(out)
    assert {"nb_critical", "omega", "frequency"} <= set(data)
    ref = branch_junction(PaperForm(epsilon=0.2, nu0=0.3, n0=0.0, nb=0.0))
    assert data["nb_critical"] == pytest.approx(ref.nb, rel=1e-12)
    m = PaperForm(epsilon=0.2, nu0=0.3, n0=0.0, nb=data["nb_critical"])
    h = frequency_polynomial(m, data["omega"])[0]
    scale = np.abs(h).max() * (1 + data["frequency"]) ** 10
    assert abs(P.polyval(data["frequency"], P.polyder(h))) < 1e-9 * scale
    rc2, out2, _ = _run(capsys, "critical", "--epsilon", "0.2", "--nu0", "0.3", "--n0",
                        "0.3", "--json")
    d2 = json.loads(out2)
    assert rc2 == 0 and d2["nb_critical"] == data["nb_critical"]
    assert d2["omega"] == data["omega"] and d2["amplitude"] != data["amplitude"]


def test_example_and_text_output(capsys):
    rc, out, _ = _run(capsys, "critical", "--example", "tongue1984")
    assert rc == 0 and out.startswith("nb_critical = ")
    assert 0.036 < float(out.split()[2]) < 0.037          # the paper's interval


@pytest.mark.parametrize("argv,fragment", [
    (["--epsilon", "1.5", "--nu0", "0.3"], "epsilon must be in (0, 1), got 1.5"),
    (["--nu0", "0.3"], "--epsilon is required"),
    (["--epsilon", "x", "--nu0", "0.3"], "epsilon must be a real number"),
    (["--epsilon", "0.2", "--nu0", "0.3", "--blade-damping", "0.1,0.1,0.2,0.1"],
     "identical blades"),
    # the junction's nb~ is the answer: a given --nb was ignored without a word
    (["--epsilon", "0.2", "--nu0", "0.3", "--nb", "5"],
     "--nb: critical solves for the blade damping nb~"),
])
def test_bad_input_exit_2(capsys, argv, fragment):
    rc, out, err = _run(capsys, "critical", *argv, "--json")
    assert rc == 2 and out == ""
    assert fragment in err and err.count("\n") == 1


def test_the_junction_is_refused_where_its_branches_do_not_exist(capsys):
    """A two-bladed rotor has periodic coefficients (no multiblade curve; it returned the
    four-bladed junction), and a linear damper has no isolated limit cycles, so no
    branches to join (it said "junction found" with a false inequality). Oracle: lco's
    own verdict on the same model (not_isolated, exit 3), and the linear analysis's
    route for two blades (Floquet, not multiblade)."""
    import json

    assert main(["critical", "--example", "tongue1984", "--n-blades", "2"]) == 2
    assert "n >= 3 identical blades" in capsys.readouterr().err
    assert main(["linear", "--example", "tongue1984", "--n-blades", "2", "--omega", "1.5",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "floquet"
    lin = ["--example", "tongue1984", "--damper", "linear:c=0.1", "--json"]
    codes, data = [], []
    for argv in (["critical"] + lin, ["lco", "--omega", "1.5"] + lin):
        codes.append(main(argv))
        data.append(json.loads(capsys.readouterr().out))
    assert codes == [3, 3] and data[0]["status"] == data[1]["status"] == "not_isolated"
    assert data[0]["nb_critical"] is None


def test_a_failed_exact_junction_makes_the_command_fail(capsys):
    """Oracle: the docstring's contract (exit 3 when either solver fails, and the JSON's
    ``success`` false): at n0~ = 5 no limit cycle reaches the junction (c = 1.185 <= 2 n0~),
    so the exact one has no seed; ``success`` was true beside ``exact_success`` false and
    exit 3."""
    code, text, _ = _run(capsys, "critical", "--epsilon", "0.04", "--nu0", "0.25", "--n0",
                         "5", "--exact", "--json")
    out = json.loads(text)
    assert code == 3
    assert out["exact_success"] is False and out["success"] is False
    assert out["status"] != "success" and "exact junction" in out["message"]
    assert np.isfinite(out["nb_critical"])           # the polynomial junction still stands
