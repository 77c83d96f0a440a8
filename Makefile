# Quick start: `make run` (reproduce the paper) and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test venv clean xml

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

xml: $(STAMP)
	$(BIN)/python scripts/generate_f16_tp1538.py

clean:
	rm -rf $(VENV) results
