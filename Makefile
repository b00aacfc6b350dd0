# Two entry points a new user needs: `make designer` and `make test`.
# Both create the virtual environment on first use and install the project into it.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: designer test bench lint

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,soccer,bench,eval]'
	touch $(STAMP)

designer: $(STAMP)
	$(BIN)/fsc designer examples/striker.fsc

test: $(STAMP)
	QT_QPA_PLATFORM=offscreen MUJOCO_GL=disable $(BIN)/python -m pytest -n 2 -q

bench: $(STAMP)
	for b in bench/*.py; do $(BIN)/python $$b || exit 1; done

lint: $(STAMP)
	$(BIN)/ruff check src tests bench
