"""The tuning layer: the ask/tell swarm (``pso``), population costs (``evaluate``),
checkpoints (``checkpoint``), the result type (``result``) and the driver
(``optimize``)."""
