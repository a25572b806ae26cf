"""The exact nonlinear equations in time: the compiled kernel, simulation, periodic orbits,
DF-vs-exact checks, the basin threshold."""
