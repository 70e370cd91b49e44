"""The model layer: what a closed loop is, as checked plain data.

``paper`` (the paper's controller, read from the core), ``expressions``, ``reference``,
``scenario`` (plant, L1 settings, gain schedule, integrator), ``signals``
(disturbance, sensor noise), ``fuzzy_gain`` (the
compiled Mamdani system), ``fuzzy_spec`` (the same as data) and ``pso_settings``.
Imports only :mod:`fuzzy_l1.errors`, :mod:`fuzzy_l1._checks` and the core.
"""
