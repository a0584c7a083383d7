# The documentation site: ./scripts/docs assembles target/docs-src from the
# repository (scripts/docs_site/build.py) and runs `mkdocs build --strict`
# here. Pinned tools: docs/requirements.txt.
site_name: aeroplate
site_description: Supersonic panel flutter of FG-GPL plates with piezoelectric flutter suppression
docs_dir: target/docs-src
site_dir: site
# Pages work from file:// (open site/index.html) without a server.
use_directory_urls: false
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            allow_inspection: false
            docstring_style: null
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            # Private names and dunders hidden; __version__ shown.
            filters: ["!^_(?!_version__$)"]
            heading_level: 2
            extensions:
              - scripts/docs_site/runtime_docstrings.py:RuntimeDocstrings

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Getting started:
      - Overview: README.md
      - The Python package: python/README.md
      - Examples: examples/README.md
  - Cases and keys:
      - Every configuration key: reference/keys.md
      - General laminates: docs/laminates.md
      - Prestress, buckling and yawed flow: docs/loads.md
      - Several patches and feedback: docs/patches.md
      - Limits and promises: docs/reliability.md
  - Analyses:
      - The model: docs/MODEL.md
      - Converged answers: docs/convergence.md
      - The B-spline basis: docs/spline.md
      - Mindlin plate theory: docs/theory-mindlin.md
      - Limit cycles and post-buckling: docs/nonlinear.md
      - Control design: docs/control.md
  - Validation:
      - Measured results: docs/RESULTS.md
      - The paper reproduced: gallery/reproduce/report.md
      - Gallery: gallery/index.md
  - Performance:
      - Side by side with numpy and panels: benches/compare/RESULTS.md
  - Reference:
      - Command line: reference/cli.md
      - Python API: docs/site/python-api.md
  - About:
      - About these docs: docs/site/about.md
      - Architecture: ARCHITECTURE.md
      - Changelog: CHANGELOG.md
