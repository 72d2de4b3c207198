site_name: mecanum-adrc
site_description: >-
  Active Disturbance Rejection Control with S-curve motion profiles for Mecanum-wheeled robots
  (Rust core, Python API).
# Build: pip install mkdocs-material 'mkdocstrings[python]' && mkdocs build --strict
# The API pages read the docstrings statically (griffe) from python/, the _core classes from
# the type stubs python/mecanum_adrc/_core.pyi: no build of the extension is needed. The metrics'
# docstrings have fields ({y}, {ref}, ...) filled at import (metrics/_docs.py); the griffe
# extension docs/api/griffe_fields.py fills them the same way for the static reading.
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  *.py
# Every link checked: to pages, to anchors, and links mkdocs cannot resolve.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
  palette:
    - scheme: default

nav:
  - Home: index.md
  - Guide:
      - The model: model.md
      - The experiment: experiment.md
      - Tuning the gains: tuning.md
      - Wheel-level plant: plant.md
      - Motion profiles: profiles.md
      - Metrics: metrics.md
      - Reliability: reliability.md
      - ROS 2 conventions: ros2.md
      - Sweeps at scale: scale.md
  - Examples: api/examples.md
  - API reference:
      - mecanum_adrc: api/package.md
      - Core classes (_core): api/core.md
      - profiles: api/profiles.md
      - metrics: api/metrics.md
      - ros2: api/ros2.md
  - Internals:
      - Architecture: architecture.md
      - Benchmarks: benchmarks.md
      - Heading loss: heading-loss.md

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            extensions:
              - docs/api/griffe_fields.py:FillFields
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
