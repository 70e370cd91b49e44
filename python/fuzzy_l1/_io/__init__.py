"""The file layer: TOML (``toml``), the scenario sections (``scenario_file``), the
``[fuzzy]`` section (``fuzzy_tables``) and whole experiment files (``experiment_file``).

Importing it installs the reader and writer behind ``Scenario.from_toml`` / ``to_toml``.
"""

from . import experiment_file as experiment_file
