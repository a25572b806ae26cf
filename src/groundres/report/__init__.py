"""The self-contained HTML report (layout only: the numbers come from the engines)."""
