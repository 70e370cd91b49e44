site_name: fuzzy_l1
site_description: Design, simulate and PSO-tune fuzzy-gain L1 adaptive controllers
docs_dir: docs
site_dir: build/site
strict: true
use_directory_urls: false

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy
  palette:
    scheme: default

nav:
  - Getting started: index.md
  - Tutorial: tutorial.md
  - The model: MODEL.md
  - Capabilities:
      - Scenario files: SCENARIO_FILES.md
      - Expressions: EXPRESSIONS.md
      - Fuzzy gain: FUZZY_GAIN.md
      - Optimisation: OPTIMIZE.md
      - Design analysis: ANALYSIS.md
      - Deploying the controller: DEPLOY.md
      - MATLAB, Octave and fuzzylite files: INTEROP.md
      - Robustness and Monte Carlo: ROBUSTNESS.md
      - Reliability and limits: RELIABILITY.md
      - Reproduction of the paper: REPRODUCTION.md
      - Performance: PERFORMANCE.md
  - Gallery: gallery.md
  - Command line: cli.md
  - API reference: api.md

exclude_docs: |
  _hooks/
  build.sh

hooks:
  - docs/_hooks/fences.py
  - docs/_hooks/math.py
  - docs/_hooks/cli_reference.py
  - docs/_hooks/gallery.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true

markdown_extensions:
  - admonition
  - tables
  - attr_list
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.details
