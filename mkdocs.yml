# The documentation site: the guides in docs/ and an API reference generated from the
# docstrings (mkdocstrings, read statically by griffe: nothing is imported or compiled).
# Built by `python3 dev.py docs` (warnings are errors) into build/site.
site_name: baretether
site_description: Mission analysis for de-orbiting satellites with bare electrodynamic tape tethers
docs_dir: docs
site_dir: build/site
theme:
  name: mkdocs
strict: true
validation:
  nav:
    omitted_files: ignore
  links:
    not_found: warn
    anchors: warn
nav:
  - Home: index.md
  - Architecture: architecture.md
  - Validation: validation.md
  - Reliability: reliability.md
  - Physics notes: physics-notes.md
  - API reference:
      - Python API: reference/api.md
      - Mission file: reference/config.md
      - Deorbit: reference/mission.md
      - Studies: reference/studies.md
      - Optimization: reference/design.md
      - Tether physics: reference/physics.md
      - Environment: reference/environment.md
      - Numerics and cache: reference/numerics.md
      - Results and files: reference/io.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: null   # reStructuredText-flavoured prose, shown as written
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            heading_level: 2
