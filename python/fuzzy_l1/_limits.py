"""The stated limits on sizes the Python side accepts (docs/RELIABILITY.md lists them).

Each guards an allocation or a loop whose size comes from a number or a file the user
gives, so that a typo (``n_particles=10**12``) or a hostile file (``/dev/zero``) ends in
a typed error that names the limit, before any memory is taken. The limits are far above
every real use of the package (the paper's PSO is 150 particles x 100 generations over
9 parameters).
"""

from __future__ import annotations

__all__ = [
    "MAX_DATA_FILE_BYTES",
    "MAX_EVAL_POINTS",
    "MAX_ITERS",
    "MAX_NESTING",
    "MAX_PARTICLES",
    "MAX_SURFACE_N",
    "MAX_SWARM_SIZE",
    "MAX_TEXT_FILE_BYTES",
    "MAX_WORKERS",
]

#: Largest scenario / experiment file read (TOML), in bytes (16 MiB).
MAX_TEXT_FILE_BYTES = 16 * 2**20
#: Largest data file read: result JSON, checkpoint, CSV reference, in bytes (256 MiB).
MAX_DATA_FILE_BYTES = 256 * 2**20
#: Deepest nesting of arrays and tables accepted in a TOML or JSON document.
MAX_NESTING = 64
#: Largest PSO population.
MAX_PARTICLES = 100_000
#: Most PSO generations in one run (the history keeps one record per generation).
MAX_ITERS = 100_000
#: Largest swarm, ``n_particles * dims`` numbers per position array.
MAX_SWARM_SIZE = 10_000_000
#: Largest ``n`` of ``FuzzyGain.surface(n)`` (an ``n x n`` grid).
MAX_SURFACE_N = 2001
#: Most points in one ``FuzzyGain.evaluate_many`` call.
MAX_EVAL_POINTS = 10_000_000
#: Most threads of one core call (the core's own bound, rust/run/batch.rs); checked here
#: too so that an integer too large for the core's conversion is the same typed error.
MAX_WORKERS = 1024
