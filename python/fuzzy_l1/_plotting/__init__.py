"""Figures for fuzzy-gain L1 results (the optional ``plot`` extra, i.e. matplotlib).

Every function builds one figure from results and returns the
:class:`matplotlib.figure.Figure`, so each works alone in a notebook or a script::

    import fuzzy_l1
    from fuzzy_l1 import plotting

    sc = fuzzy_l1.paper_scenario(1)
    fixed = fuzzy_l1.simulate(sc)
    fuzzy = fuzzy_l1.simulate(sc, fuzzy_l1.PAPER_REFERENCE_PARAMS)
    fig = plotting.plot_response([fixed, fuzzy], zoom=1.0)
    fig.savefig("case1.png", dpi=150)

matplotlib is imported inside the functions (not at module import) so that the core
package works without the extra. Figures are created through ``pyplot`` so that notebooks
display them; scripts that make many figures should ``plt.close(fig)`` after saving.

Units: time in s, the filter gain ``k`` in 1/s (``u̇_ad = −k(η̂ − kg r)``); the paper's
plant is abstract, so ``r, y, e, u`` are in arbitrary units (a.u.) and the normalised
fuzzy inputs are dimensionless.

The figures are grouped by family: ``fuzzy_sets`` (membership functions, control surface),
``convergence`` (the swarm's history), ``response`` (time responses), over ``base`` (style,
accepted gain types, matplotlib on first use). This module only re-exports.
"""

from .convergence import plot_convergence
from .fuzzy_sets import plot_control_surface, plot_input_mfs, plot_output_mfs
from .response import PANELS, plot_response

__all__ = [
    "plot_input_mfs",
    "plot_output_mfs",
    "plot_control_surface",
    "plot_convergence",
    "plot_response",
    "PANELS",
]
