site_name: wheelrail
site_description: Dynamic wheel-rail forces at high speed with time-domain moving Green's functions
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            members_order: source
            heading_level: 3
nav:
  - Getting started: index.md
  - Concepts: concepts.md
  - The model and its conventions: model.md
  - Command line: cli.md
  - Scenario files: scenarios.md
  - Validation: validation.md
  - Architecture: architecture.md
  - API reference: api.md
