"""``groundres simulate`` command.

Oracles: the JSON printed equals the library result for the same inputs
(``groundres.simulate``, compared exactly); bad input gives exit status 2,
one line on stderr and nothing on stdout (workplace CLI contract); ``--plot``
writes a PNG file (checked by its signature bytes).
"""

import json

import pytest

from groundres.cli import main
from groundres.model import PaperForm
from groundres import simulate

BASE = ["simulate", "--epsilon", "0.2", "--nu0", "0.3", "--n0", "0.02", "--nb", "0.04"]


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_json_matches_library(capsys):
    code, out, err = _run(capsys, BASE + ["--omega", "2", "--tau", "400", "--init",
                                          "lco:upper", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert {"amplitude", "frequency", "harmonics", "status"} <= set(data)
    model = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)
    ref = simulate(model, 2.0, 400.0, "lco:upper", rtol=1e-9, atol=1e-9 * 1e-3)
    assert data["status"] == ref.status.code == "periodic"
    assert data["amplitude"] == ref.amplitude
    assert data["harmonics"] == ref.harmonics.tolist()


def test_blades_plot_and_dimensional(capsys, tmp_path):
    png = tmp_path / "sim.png"
    code, out, err = _run(capsys, ["simulate", "--example", "hammond1974_x", "--omega", "1.0",
                                   "--tau", "60", "--equations", "blades2", "--init", "x0=0.05",
                                   "--plot", str(png), "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert data["equations"] == "blades2" and "amplitude_m" in data
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("extra, word", [
    (["--omega", "2", "--init", "lco:sideways"], "init"),
    (["--omega", "1:3"], "omega"),
    (["--omega", "2", "--tau", "-5"], "tau"),
    (["--omega", "2", "--equations", "blades"], "kappa"),
    (["--omega", "2", "--equations", "coleman"], "equations"),
    (["--omega", "abc"], "omega"),
    (["--omega", "2", "--harmonics", "x"], "harmonics"),
])
def test_bad_input_exit_2_one_line(capsys, extra, word):
    code, out, err = _run(capsys, BASE + extra)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and word in err
