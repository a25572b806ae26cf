"""Tongue (1984) itself: the inferred parameter set, its statement table, the dimensional scales."""
