"""Plots (the only subpackage that imports matplotlib).

Each area module (``linear``, ``lco``, ``sim``) has plot functions taking a result
and an optional ``ax`` and returning the axes, and a ``PAPER_FIGURES`` mapping of
figure names to functions that build the paper's figure and return it.
"""
