"""Generic numerics that know nothing of rotors: Newton, continuation, shooting, intervals,
polynomials, spectra, the ODE integrator, interrupts, distributions, sampling, probabilities
and Sobol' indices."""
