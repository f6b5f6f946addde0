# The two commands of the README: `make study` and `make test`.
# Both create the virtual environment .venv on first use (Python >= 3.11 as `python3`).
PYTHON ?= python3
VENV   ?= .venv
CORES  ?= all
CONFIG ?= config/config.yaml
BIN    := $(VENV)/bin

.PHONY: study quick test lint bench clean-results

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

study: $(BIN)/.installed
	$(BIN)/snakemake --cores $(CORES) --configfile $(CONFIG)

quick: $(BIN)/.installed
	$(BIN)/snakemake --cores $(CORES) --configfile config/quick.yaml

test: $(BIN)/.installed
	$(BIN)/python -m pytest

lint: $(BIN)/.installed
	$(BIN)/ruff check src tests workflow benchmarks

bench: $(BIN)/.installed
	for b in benchmarks/bench_*.py; do $(BIN)/python $$b || exit 1; done

clean-results:
	rm -rf results logs .snakemake
