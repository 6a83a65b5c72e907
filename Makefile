# Every target builds its own virtual environment; nothing relies on a hand install.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv run compare test test-fast bench convergence zoo random-cells browser clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,bench]'
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/cobotplan optimize configs/paper_cell.yaml

compare: $(STAMP)
	$(VENV)/bin/cobotplan compare configs/paper_cell.yaml --rrt

# one pytest worker per core; a module stays on one worker (tests/conftest.py)
PYTEST := $(PY) -m pytest -q -n auto --dist loadgroup

test: $(STAMP) browser
	$(PYTEST)

# Debian's chromium for the browser test of the cycle page, where it can be installed; else that test skips
browser:
	@command -v chromium >/dev/null 2>&1 || { [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 && \
	  (timeout 300 apt-get install -y -qq chromium >/dev/null 2>&1 || \
	   (timeout 300 apt-get update -qq >/dev/null 2>&1 && timeout 300 apt-get install -y -qq chromium >/dev/null 2>&1)); } || \
	  echo "chromium not installed: the browser test of the cycle page will skip"

test-fast: $(STAMP)
	$(PYTEST) -m "not slow"

bench: $(STAMP)
	$(PY) benchmarks/run.py

convergence: $(STAMP)
	$(PY) benchmarks/convergence.py

zoo: $(STAMP)
	$(PY) benchmarks/zoo.py

# seeded random clutter: CELLS=8 SEED=1 by default
random-cells: $(STAMP)
	$(PY) benchmarks/random_cells.py $(or $(CELLS),8) $(or $(SEED),1)

clean:
	rm -rf $(VENV) results/paper_cell results/zoo results/random results/random_arm
	find cobotplan -name '*.nbi' -o -name '*.nbc' | xargs rm -f
	rm -rf $${XDG_CACHE_HOME:-$$HOME/.cache}/cobotplan
