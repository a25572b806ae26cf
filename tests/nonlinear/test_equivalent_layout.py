"""The equivalent linearisation split by question keeps every public name where it was.

Oracle: the import paths of before the split (``groundres``, ``groundres.nonlinear``,
``groundres.nonlinear.equivalent``) give the very objects of the modules that now define
them; a name dropped from a re-export fails here.
"""

import importlib

import groundres
import groundres.nonlinear as nonlinear
from groundres.nonlinear import equivalent

#: name -> module that defines it
DEFINED = {
    "equivalent_cycles": "equivalent", "equivalent_response": "equivalent",
    "equivalent_coefficients": "equivalent_model", "EquivalentModel": "equivalent_model",
    "EquivalentCycle": "equivalent_results", "EquivalentCycles": "equivalent_results",
    "EquivalentResponse": "equivalent_results",
}


def test_every_name_resolves_to_its_defining_module_everywhere():
    for name, module in DEFINED.items():
        obj = getattr(importlib.import_module(f"groundres.nonlinear.{module}"), name)
        assert getattr(equivalent, name) is obj, name
        assert getattr(nonlinear, name) is obj, name
        assert name in equivalent.__all__
        if name != "equivalent_coefficients":      # not re-exported at the top level
            assert getattr(groundres, name) is obj, name
