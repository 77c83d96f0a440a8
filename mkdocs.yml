# The docs site: pip install mkdocs-material && mkdocs build (or mkdocs serve).
# The pages under docs/results/ include generated tables (docs/results/index.md).
site_name: nfc
site_description: Neuro-flight-control research on JSBSim
docs_dir: docs
theme: material
nav:
  - Overview: index.md
  - Guide: guide.md
  - The F-16 model: model.md
  - The controller: controller.md
  - The controller contract: controller_contract.md
  - Speed: speed.md
  - Results:
      - results/index.md
      - The paper's roll: results/reproduction.md
      - Validation: results/validation_results.md
      - Ablation: results/ablation_results.md
      - Test: results/test_results.md
  - Design decisions: decisions.md
markdown_extensions:
  - pymdownx.snippets
  - tables
  - admonition
