"""Linear stability: eigenvalues and bands, the paper's neutral curves (Eqs. 13-14), Floquet
theory, Deutsch's criterion, design answers."""
