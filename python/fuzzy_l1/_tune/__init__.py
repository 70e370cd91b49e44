"""The tuning layer: the ask/tell swarm (``pso``), the other methods (``methods``),
population costs (``evaluate``), named paths and valid sets (``paths``, ``repair``,
``path_problem``, ``tunable``), checkpoints (``checkpoint``), the result type
(``result``), the problem set-ups (``job``, ``problem``, ``variants``, ``run_state``) and
the driver (``optimize``)."""
