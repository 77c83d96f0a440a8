# Quick start: `make run` (reproduce the paper) and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test lint wheel-check venv clean clean-cache xml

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

# The import layers of pyproject.toml ([tool.importlinter]).
lint: $(STAMP)
	$(BIN)/lint-imports

# Build the wheel, install it into a fresh venv and use it from another directory.
wheel-check: $(STAMP)
	bash scripts/wheel_check.sh $(PYTHON)

xml: $(STAMP)
	$(BIN)/python scripts/generate_f16_tp1538.py

clean:
	rm -rf $(VENV) results out

# numba's cached kernels (docs/guide.md, "Reproducibility"): drop them after editing a kernel.
clean-cache:
	find nfc -name '*.nbi' -delete -o -name '*.nbc' -delete
