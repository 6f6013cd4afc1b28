# Two commands set everything up on a fresh machine with Python 3.11 and make:
#   make demo   create .venv, install, run the built-in example, write out/ (netCDF + PNG figures)
#   make test   same set-up, then the whole test suite (two workers: pytest-xdist, one file per unit of work)
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test bench clean figures

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "make: $(PYTHON) not found (set PYTHON=...)"; exit 2; }
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m stickslip.demo --out out

test: $(STAMP)
	$(PY) -m pytest -q -n 2 --dist loadgroup

# the engine's speed is compared in the same run with this revision's (before the contact-generic engine)
BENCH_BASELINE ?= d27a7dd
bench: $(STAMP)
	$(PY) benchmarks/engine.py --baseline $(BENCH_BASELINE)
	$(PY) benchmarks/sweep.py

clean:
	rm -rf $(VENV) out build src/*.egg-info
