# tripoly -- set-up, tests and the main job.  Every target installs what is missing first.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
APT_PACKAGES := libcdd-dev libgmp-dev libcdd-tools topcom lrslib polymake normaliz-bin
STAMP := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.installed-docs
PYTEST_ARGS ?=

.PHONY: demo test test-all test-slow lint format deps venv clean certificates docs dist-check sage-venv

demo: $(STAMP)
	$(BIN)/tripoly reproduce --certificates certificates

test: $(STAMP) lint
	$(BIN)/pytest -m "not slow" $(PYTEST_ARGS)

test-all: $(STAMP)
	$(BIN)/pytest $(PYTEST_ARGS)

test-slow: $(STAMP)
	$(BIN)/pytest -m slow $(PYTEST_ARGS)

lint: $(STAMP)
	$(BIN)/ruff check geometry polytopes formulations proofs tripoly tests benchmarks tools conftest.py docs/conf.py
	$(BIN)/mypy

# The documentation site, offline, into docs/_build/html.  SPHINXOPTS=-W (as in CI) turns
# warnings into errors.
SPHINXOPTS ?=
docs: $(DOCS_STAMP)
	$(BIN)/sphinx-build -b html -q $(SPHINXOPTS) docs docs/_build/html
	@echo "docs: docs/_build/html/index.html"

$(DOCS_STAMP): pyproject.toml $(STAMP)
	$(BIN)/python -m pip install -q -e '.[test,docs]'
	touch $(DOCS_STAMP)

# Build the wheel and the sdist, install each (not editable) into a fresh venv and run the
# test suite against the installed copy.
dist-check: $(STAMP)
	tools/check_dist.sh

format: $(STAMP)
	$(BIN)/ruff format geometry polytopes formulations proofs tripoly tests benchmarks tools conftest.py docs/conf.py

# System packages: cddlib + GMP headers (pycddlib's exact GMP module is compiled against
# them), cddlib's own tools, TOPCOM and polymake (cross-checks), lrslib and normaliz
# (second and third vertex backends).  --no-install-recommends keeps polymake to ~40 MB.
deps:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if ! $(PYTHON) -m venv --help >/dev/null 2>&1; then missing="$$missing python3-venv"; fi; \
	if [ -n "$$missing" ]; then \
	  echo "installing system packages:$$missing"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(STAMP): pyproject.toml | deps
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	$(BIN)/python -m ipykernel install --user --name tripoly >/dev/null 2>&1 || true
	touch $(STAMP)

venv: $(STAMP)

# Sage (passagemath wheels, ~700 MB, ~75 s) in its own venv for the `sage` reference tests
sage-venv:
	test -x .venv-sage/bin/python || $(PYTHON) -m venv .venv-sage
	.venv-sage/bin/python -m pip install -q --only-binary=:all: 'passagemath-polyhedra>=10.8'

clean:
	rm -rf $(VENV) build dist *.egg-info .pytest_cache .mypy_cache .ruff_cache certificates docs/_build docs/_generated
