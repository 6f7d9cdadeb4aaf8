PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test agree bench msl clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	@# an editable install with a package-dir mapping always tells how it was done: keep the
	@# log, and show it only when the install fails
	$(BIN)/python -m pip install --quiet -e '.[test]' > $(VENV)/install.log 2>&1 \
		|| (cat $(VENV)/install.log; exit 1)
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/polesynth run specs/servovalve/fig4_step.spec --out out/fig4_step.csv --plot out/fig4_step.png

test: $(STAMP)
	@# the suite in two processes: the machine has two cores, and the tests are independent
	$(BIN)/python -m pytest -q -n 2

agree: $(STAMP)
	$(BIN)/python tests/agreement.py --fmu

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

msl: $(STAMP)
	$(BIN)/python benchmarks/msl.py

clean:
	rm -rf $(VENV) build *.egg-info
