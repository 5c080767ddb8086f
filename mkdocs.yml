site_name: Adaptive motivation in a basal-ganglia robot
site_description: A PyBullet reproduction of Coninx, Guillot & Girard's adaptive motivation in the contracting basal ganglia model
docs_dir: docs
site_dir: site
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
plugins:
  - search
  - mkdocs-jupyter:
      include: ["tutorial.py"]
      execute: false
      include_source: true
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [.]
      check_paths: true
nav:
  - Home: index.md
  - Architecture: architecture.md
  - Tutorial (notebook): tutorial.py
  - Guides:
      - Running the model: guides/running.md
      - Two bodies: guides/bodies.md
      - Scenario files: guides/scenario-files.md
      - Your own arena: guides/own-arena.md
      - Adding a channel: guides/channels.md
      - Bring your own selector: guides/selectors.md
      - Gymnasium environment: guides/gym.md
      - Frames and videos: guides/frames-and-videos.md
  - Results:
      - The experiments (Table 1, Fig. 6): results/experiments.md
      - Selectors compared, Girard 2008: results/selectors.md
      - Parameters and how they were chosen: results/parameters.md
  - Speed: speed.md
  - Contributing: contributing.md
  - Changelog: changelog.md
  - API reference:
      - selection: reference/selection.md
      - robot: reference/robot.md
      - behaviours: reference/behaviours.md
      - scenarios: reference/scenarios.md
