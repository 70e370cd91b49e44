"""The compiled core ``fuzzy_l1._core`` (Rust, PyO3), imported in this one place.

The import graph that ``lint-imports`` checks cannot see an extension module, so it reads
``from . import _core`` as an import of the package ``fuzzy_l1`` itself; the layers
contract in pyproject.toml exempts exactly this line. Every other module takes ``_core``
from here.
"""

from . import _core

__all__ = ["_core"]
