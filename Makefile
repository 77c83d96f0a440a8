# Quick start: `make run` (reproduce the paper), `make test` and `make docs`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed

.PHONY: run test lint docs wheel-check venv clean clean-cache xml

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

run: $(STAMP)
	$(BIN)/nfc reproduce --out results

test: $(STAMP)
	$(BIN)/python -m pytest -q

$(DOCS_STAMP): $(STAMP)
	$(BIN)/pip install --quiet -e '.[docs]'
	touch $(DOCS_STAMP)

# The docs site into site/ (mkdocs.yml); --strict: any warning fails the build.
docs: $(DOCS_STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir site

# The import layers of pyproject.toml ([tool.importlinter]).
lint: $(STAMP)
	$(BIN)/lint-imports

# Build the wheel, install it into a fresh venv and use it from another directory.
wheel-check: $(STAMP)
	bash scripts/wheel_check.sh $(PYTHON)

xml: $(STAMP)
	$(BIN)/python scripts/generate_f16_tp1538.py

clean:
	rm -rf $(VENV) results out site

# numba's cached kernels (docs/guide.md, "Reproducibility"): drop them after editing a kernel.
clean-cache:
	find nfc -name '*.nbi' -delete -o -name '*.nbc' -delete
