# Every target creates or updates .venv first, so a fresh clone needs only `make run` or `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
HOST   ?= 127.0.0.1
PORT   ?= 8050
export HOST PORT

.PHONY: install run test lint bench clean

$(STAMP): pyproject.toml $(wildcard */__init__.py)
	@echo "installing dependencies into $(VENV): about 2 minutes the first time, quiet meanwhile"
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	@touch $(STAMP)
	@echo "$(VENV) is ready"

install: $(STAMP)

run: install
	$(BIN)/python app.py

# ruff check only: no formatter runs, the code keeps its hand-aligned continuation lines, so
# no "fmt: skip" marker is needed (and the lint refuses one)
lint: install
	$(BIN)/ruff check .
	@! grep -rn --include='*.py' --exclude-dir=.venv 'fmt: skip' . || (echo 'no fmt: skip markers: no formatter runs' && false)

test: lint
	$(BIN)/python -m pytest

bench: install
	@for f in benchmarks/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
