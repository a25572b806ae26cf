"""The unstable rotor-speed bands of a model: one result type for every linear route.

A leaf module (it imports no model and no analysis), so that the multiblade route
(:mod:`groundres.linear.eigen`) and the Floquet route (:mod:`groundres.linear.floquet`)
return the same type without importing each other.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..status import Status

__all__ = ["UnstableBands"]


@dataclass(frozen=True)
class UnstableBands:
    """The unstable rotor-speed bands of a model over ``omega_range`` (a sequence of Band).

    Iterating, indexing and ``len`` act on ``bands`` (ascending in omega~), so the
    result reads like the list of bands it holds. ``method`` is ``"multiblade"``
    (eigenvalues of Eqs. 7-9) or ``"floquet"`` (Floquet exponents of Eqs. 1-2).
    ``model`` is the model analysed (a Rotorcraft or a GroundModel).
    """

    model: object
    omega_range: tuple
    bands: tuple
    method: str = "multiblade"
    success: bool = True
    status: Status = Status.SUCCESS
    message: str = ""

    def __iter__(self):
        return iter(self.bands)

    def __len__(self):
        return len(self.bands)

    def __getitem__(self, k):
        return self.bands[k]

    def __eq__(self, other):
        if isinstance(other, (list, tuple)):        # reads like the list of its bands
            return list(self.bands) == list(other)
        if not isinstance(other, UnstableBands):
            return NotImplemented
        return (self.omega_range, self.bands, self.method) == (other.omega_range, other.bands,
                                                              other.method)

    __hash__ = None

    def as_lists(self) -> list:
        """``[[low, high], ...]``."""
        return [b.as_list() for b in self.bands]

    def to_dict(self) -> dict:
        return {"omega_range": list(self.omega_range), "method": self.method,
                "bands": [b.to_dict() for b in self.bands], "success": self.success,
                "status": self.status.code, "message": self.message}
