# The documentation site: pip install '.[docs]' && mkdocs build   (output in site/)
site_name: hrspec
site_description: Hierarchical reactive controller synthesis (Schmuck & Majumdar)
docs_dir: docs
strict: false
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - DSL reference: dsl.md
  - Formula syntax: syntax.md
  - CLI reference: cli.md
  - Semantics: semantics.md
  - LTL to DBA: ltl2dba.md
  - Benchmarks: benchmarks.md
  - API: api.md
  - Design: design.md
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            show_source: false
            docstring_style: numpy
