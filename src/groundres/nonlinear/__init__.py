"""Describing-function limit cycles: describing functions, every cycle at a speed, branches,
jumps, the junction, asymptotics."""
