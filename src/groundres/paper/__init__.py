"""Tongue (1984) itself: the inferred parameter set, its statement table, the dimensional scales."""

from ..exports import lazy_exports

_EXPORTS = {
    'parameters': (
        'TONGUE1984', 'PaperFit', 'fit_paper_parameters', 'paper_features', 'StatementRow',
        'statement_rows', 'omega2', 'linear_band_edges', 'NB_JUNCTION_TARGET', 'TARGETS',
    ),
    'scales': ('PAPER_RANGES', 'DimensionalScales', 'infer_scales', 'peak_response',),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
