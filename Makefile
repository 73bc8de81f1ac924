# Two entry points for a fresh machine: `make figures` and `make test`.
# Both create (or reuse) .venv and install exactly the pinned versions.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.shapediam-installed

.PHONY: figures test bench claims constraints clean-venv

$(STAMP): pyproject.toml requirements/constraints.txt
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -c requirements/constraints.txt -e '.[test,notebooks]'
	$(PY) -m ipykernel install --sys-prefix --name python3 >/dev/null
	@touch $@

figures: $(STAMP)
	$(PY) -m shapediam.repro --out figures

test: $(STAMP)
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) -m paper_repro.run_benchmarks

claims: $(STAMP)
	$(PY) -m paper_repro.claims

constraints: $(STAMP)
	$(PY) -m pip freeze --exclude-editable | grep -v '^shapediam' > requirements/constraints.txt

clean-venv:
	rm -rf $(VENV)
