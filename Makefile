# Two commands for a new user: `make bench` (the main job) and `make test` (the whole suite).
# Both create .venv on first use and install sdx and every built-in plugin, pinned by constraints.txt.

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
PLUGIN_DIRS := $(sort $(dir $(wildcard plugins/*/*/pyproject.toml)))
STAMP := $(VENV)/.installed

.PHONY: bench test lint clean

$(STAMP): pyproject.toml constraints.txt $(wildcard plugins/*/*/pyproject.toml)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev]" $(addprefix -e ,$(PLUGIN_DIRS))
	touch $@

# Until `sdx bench` is built this runs what exists: the hand list, the hand checks and the
# benchmark scripts.
bench: $(STAMP)
	$(BIN)/sdx hands list
	$(BIN)/sdx hands check $$($(BIN)/sdx hands list --json | $(BIN)/python -c "import json,sys; print(' '.join(h['name'] for h in json.load(sys.stdin)))") | grep -E "PASS|FAIL"
	for script in benchmarks/*.py; do $(BIN)/python $$script || exit 1; done

test: $(STAMP)
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check sdx plugins tests benchmarks

clean:
	rm -rf $(VENV)
