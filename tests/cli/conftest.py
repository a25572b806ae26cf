"""Helpers shared by the command-line tests."""


def overriding(base, extra):
    """``base + extra`` without the options of ``base`` that ``extra`` gives again (an
    option given twice is refused)."""
    again = {a for a in extra if a.startswith("--")}
    out, k = [], 0
    while k < len(base):
        takes = k + 1 < len(base) and not base[k + 1].startswith("--")
        if base[k] not in again:
            out += base[k:k + 1 + takes]
        k += 1 + takes
    return out + extra


def uncertainty_table(samples: int) -> str:
    """An ``[uncertainty]`` table to append to an SI model file: its lag damper uniform on
    3000-5000 N m s/rad, ``samples`` Monte Carlo samples."""
    return f"""
[uncertainty]
samples = {samples}
method = "mc"

[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {{distribution = "uniform", low = 3000.0, high = 5000.0}}
"""


def one_line_error(capsys, argv) -> str:
    """``groundres.cli.main(argv)`` refused: exit 2, nothing on stdout and one line on
    stderr, no traceback; returns that line."""
    from groundres.cli import main

    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert (code, out, err.count("\n")) == (2, "", 1), (code, out[:200], err)
    assert "Traceback" not in err
    return err
