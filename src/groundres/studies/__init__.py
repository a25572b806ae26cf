"""Parameter sweeps: the spec, the analyses, the resumable run, the chunk store, Dask."""

from ..exports import lazy_exports

_EXPORTS = {
    'analyses': ('Variable', 'Analysis', 'ANALYSES', 'get_analysis',),
    'cluster': ('dask_client', 'run_chunks',),
    'cycle_risk': ('LimitCycleRisk', 'LimitCycleBound',),
    'growth': ('growth_rates',),
    'reliability': ('ReliabilityResult', 'limit_cycle_risk',),
    'run': ('SweepResult', 'run_sweep', 'sweep', 'load_sweep', 'spec_from_dict',),
    'spec': (
        'SweepSpec', 'make_spec', 'compute_chunk', 'warm_up', 'STATUS', 'model_parameters',
    ),
    'store': ('ChunkStore',),
    'uncertainty': ('Uncertainty', 'read_uncertainty', 'SampledModels', 'FAILURE_PREFIX',),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
