"""The deployed controller from Python (docs/DEPLOY.md): :func:`deploy` builds a
:class:`DiscreteController` that steps the no_std crate's own ``step``;
:meth:`DiscreteController.check` gives the frozen-gain stability verdict
(:class:`DiscreteCheck`); :meth:`DiscreteController.export_c` and
:meth:`DiscreteController.export_rust` write it out with recorded test vectors."""

from .check import DiscreteCheck
from .controller import DiscreteController
from .deploy import deploy

__all__ = ["DiscreteCheck", "DiscreteController", "deploy"]
