# The two commands of the README. Both create .venv (if missing) and install liftpin with its test and OpenSim
# extras; the install is redone when pyproject.toml changes.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
GAIT10 := ../shared/external/opensim-models/gait10dof18musc.osim
RAJAGOPAL := ../shared/external/opensim-models/Rajagopal2016.osim
POSE2SIM := ../shared/external/pose2sim/Model_Pose2Sim_muscles_flex.osim

.PHONY: run test lint bench install clean readme readme-studies

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test,opensim]'
	touch $(STAMP)

install: $(STAMP)

# The main job: the reference subject's models and predictions (results, figures and report.html under export/),
# then the README's results tables regenerated from them.
run: $(STAMP)
	$(BIN)/liftpin models --out models/urdf
	$(BIN)/liftpin predict pipelines/subject8_2d.toml --out export/subject8_2d
	$(BIN)/liftpin predict pipelines/ayoub1998_sagittal5_16kg.toml --out export/ayoub1998_sagittal5_16kg
	$(BIN)/liftpin predict pipelines/subject8_3d.toml --out export/subject8_3d
	$(BIN)/liftpin predict pipelines/lift15kg_held_2d.toml --out export/lift15kg_held_2d
	@if [ -f $(GAIT10) ]; then $(BIN)/liftpin muscles export/subject8_2d --model $(GAIT10) --target gait10dof18musc; \
	else echo "skipping muscle forces: $(GAIT10) not found"; fi
	@if [ -f $(RAJAGOPAL) ]; then $(BIN)/liftpin muscles export/subject8_2d --target rajagopal2016 --model $(RAJAGOPAL) && \
	$(BIN)/liftpin muscles export/subject8_2d --target rajagopal2016 --model $(RAJAGOPAL) --method cmc; \
	else echo "skipping Rajagopal2016 muscle forces: $(RAJAGOPAL) not found"; fi
	@if [ -f $(POSE2SIM) ]; then $(BIN)/liftpin muscles export/subject8_3d --target pose2sim --model $(POSE2SIM); \
	else echo "skipping Pose2Sim muscle forces: $(POSE2SIM) not found"; fi
	$(BIN)/python benchmarks/readme_results.py
	$(BIN)/python benchmarks/independent_checks.py
	$(BIN)/python benchmarks/lift_kinematics.py

# Every generated README block from this tree, for a change that moves the predictions: the main job (`make run`,
# CMC included when ../shared is present) beside the studies that solve the pipelines themselves (sensitivity,
# calibration, standing up, end hold, end margin, end discomfort, BLAS kernels), two lanes on the two cores (the blocks are written under a lock), then the
# blocks that measure time, alone: the sweep throughput and the speed table. The Moco comparison (make bench)
# uses constant torque bounds and is left out. 1 h 38 min here (d6883d7); the prose around the blocks is not regenerated.
readme: $(STAMP)
	$(MAKE) --no-print-directory -j2 run readme-studies
	$(BIN)/python benchmarks/sweep_throughput.py
	set -o pipefail; $(BIN)/python benchmarks/profile.py --readme | tee benchmarks/results/profile.txt

readme-studies: $(STAMP)
	$(BIN)/python benchmarks/sensitivity.py --3d
	$(BIN)/python benchmarks/calibration_table.py --3d
	$(BIN)/python benchmarks/stand_up.py
	$(BIN)/python benchmarks/end_hold.py
	$(BIN)/python benchmarks/end_off_limits.py --3d
	$(BIN)/python benchmarks/end_discomfort.py --3d
	$(BIN)/python benchmarks/blas_kernels.py

# The default test suite (slow tests deselected; see pyproject markers) on two worker processes (pytest-xdist;
# CI has 2 cores, and every IPOPT solve runs on one thread), then the linter. TEST_WORKERS=1 runs it serially.
# --dist loadfile keeps each test file on one worker, so a module's fixture (a prediction) is built once, not
# once per worker that happens to run one of its tests.
TEST_WORKERS ?= 2
test: $(STAMP)
	$(BIN)/python -m pytest -m "not slow" -q -n $(TEST_WORKERS) --dist loadfile
	$(BIN)/ruff check src tests benchmarks

# Speed: the symbolic dynamics, liftpin against Moco (when OpenSim is installed), then the verified reference
# predictions against issue 13's targets (the README's speed block); outputs kept in benchmarks/results/.
bench: $(STAMP)
	set -o pipefail; $(BIN)/python benchmarks/dynamics.py | tee benchmarks/results/dynamics.txt
	set -o pipefail; if $(BIN)/python -c "from liftpin import opensim_tools as o; raise SystemExit(not o.available())"; \
	then $(BIN)/python benchmarks/moco_baseline.py | tee benchmarks/results/moco_baseline.txt; \
	else echo "skipping the Moco baseline: OpenSim is not installed"; fi
	set -o pipefail; $(BIN)/python benchmarks/profile.py --readme | tee benchmarks/results/profile.txt

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
