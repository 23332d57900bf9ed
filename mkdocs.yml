# The documentation site: the pages of docs/, built by `make docs-site` into build/site and
# checked by `make test` with --strict (a broken link or a page missing from nav fails).
site_name: Stewart platform firmware and simulator
site_description: Firmware, a simulator and an operator station for a low-cost 6-DOF Stewart platform
docs_dir: docs
site_dir: build/site
strict: true
use_directory_urls: false
theme:
  name: material
  features:
    - navigation.sections
    - toc.integrate
  palette:
    primary: blue grey
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
nav:
  - Home: index.md
  - Getting started:
      - Status: status.md
      - Bringing up a platform: bringup.md
      - Building: building.md
      - Contributing: contributing.md
  - Using it:
      - Simulation: simulation.md
      - Campaigns: campaigns.md
      - Operating it over the link: operating.md
      - The workspace: workspace.md
      - Frames and the pivot point: frames.md
      - Motion from the world: motion.md
      - From Python: python.md
  - Boards:
      - On the Zynq: zynq.md
      - On the myRIO: myrio.md
      - The PL I/O block: pl_io.md
  - Reference:
      - Architecture: architecture.md
      - Hardware: hardware.md
      - Model, control and estimation: model.md
      - Controllers: controllers.md
      - Estimators: estimators.md
      - Protocol: protocol.md
      - Fixed point: fixedpoint.md
      - Faults: faults.md
      - Parameters: parameters.md
