site_name: wbmp
site_description: Whole-body motion planning for the RobuTER/ULM mobile manipulator
repo_name: wbmp
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  griffe_roles.py

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

markdown_extensions:
  - admonition
  - attr_list
  - footnotes
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.snippets:
      base_path: [docs]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - docs/griffe_roles.py:SphinxRoles
            docstring_style: numpy
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            merge_init_into_class: true
            filters: ["!^_"]
            heading_level: 2

# Every page is in the nav and every nav entry exists (`mkdocs build --strict` fails otherwise).
validation:
  nav:
    not_found: warn
    omitted_files: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

nav:
  - Home: index.md
  - Commands: commands.md
  - Design contract: design.md
  - Architecture: architecture.md
  - How each stage works:
      - Overview: stages/index.md
      - Perception (world, map, SDF): stages/perceive.md
      - Goal configurations: stages/goal.md
      - Seed: stages/seed.md
      - Trajectory optimisation: stages/optimise.md
      - Timing: stages/timing.md
      - Verification: stages/verify.md
      - Execution check and wbmp run: stages/execute.md
      - Robot model: stages/robot.md
  - Sensing in partly seen rooms: sensing.md
  - Replanning policy: replanning.md
  - Taking over at speed: take-over.md
  - Replan latency, what it measures: replan-latency.md
  - Look before reaching (unknown observe): observe.md
  - The run page: run-page.md
  - Optimiser back-ends: optimiser.md
  - Performance (maps, sensing): performance.md
  - Search budgets (counts, not clocks): search-budgets.md
  - Judge (wbmp verify): judge.md
  - ROS bags: rosbag.md
  - Planning service (wbmp serve): serve.md
  - Benchmarks:
      - Method: benchmarks-method.md
      - Latest report: benchmarks/report.md
      - Measurement history: benchmarks/history.md
  - Python API:
      - wbmp.problem: api/problem.md
      - wbmp.solution: api/solution.md
      - wbmp.planning: api/planning.md
      - wbmp.run: api/run.md
      - The world and the judge: api/world.md
      - wbmp.robot: api/robot.md
      - wbmp.errors: api/errors.md
