"""The self-contained HTML report (layout only: the numbers come from the engines)."""

from ..exports import lazy_exports

_EXPORTS = {
    'common': (
        'Context', 'Units', 'table', 'figure', 'fig', 'NotApplicable',
        'require_identical_blades', 'glance',
    ),
    'linear': ('linear_section',),
    'page': ('Report', 'build_report', 'write_report', 'SECTIONS',),
    'sections': ('model_section', 'lco_section', 'junction_section', 'df_section',),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
