# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
OUT    ?= build/demo

.PHONY: demo test bench bench-instructions fuzz install install-test samples clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

# Re-install only when the project's dependencies change.
$(VENV)/.installed: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[physics]'
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@ $(VENV)/.installed

install: $(VENV)/.installed
install-test: $(VENV)/.installed-test

## demo: the main job on the bundled sample data
demo: install
	@mkdir -p $(OUT)
	$(VENV)/bin/mocaptk info sample_data/wave_figure8.c3d
	$(VENV)/bin/mocaptk info sample_data/arm_head_exercise.mediapipe.json
	$(VENV)/bin/mocaptk convert --force sample_data/wave_figure8.c3d $(OUT)/wave_figure8.parquet
	$(VENV)/bin/mocaptk convert --force sample_data/wave_figure8.c3d $(OUT)/wave_figure8.trc
	$(VENV)/bin/mocaptk convert --force sample_data/arm_head_exercise.mediapipe.json $(OUT)/arm_head_exercise.csv
	$(VENV)/bin/mocaptk clean --force sample_data/wave_figure8.c3d $(OUT)/wave_figure8.clean.parquet --report $(OUT)/wave_figure8.clean.json
	$(VENV)/bin/mocaptk ik --force $(OUT)/wave_figure8.clean.parquet --robot icub --shoulder-offset 0.04 --elbow-width 0.07 -o $(OUT)/wave_figure8.icub.parquet
	$(VENV)/bin/mocaptk ik --force sample_data/arm_head_exercise.mediapipe.json --robot pepper -o $(OUT)/arm_head_exercise.pepper.csv
	$(VENV)/bin/mocaptk ik --force sample_data/arm_head_exercise.mediapipe.json --robot nao -o $(OUT)/arm_head_exercise.nao.csv
	@mkdir -p out
	$(VENV)/bin/mocaptk retarget --force sample_data/wave_figure8.c3d --robot icub --timing human -o out/wave_figure8.icub.parquet --report out/wave_figure8.icub.report.json
	$(VENV)/bin/mocaptk retarget --force sample_data/arm_head_exercise.mediapipe.json --robot pepper -o out/arm_head_exercise.pepper.naoqi.json --report out/arm_head_exercise.pepper.report.json
	$(VENV)/bin/mocaptk retarget --force sample_data/arm_head_exercise.mediapipe.json --robot pepper -o out/arm_head_exercise.pepper.csv
	$(VENV)/bin/mocaptk retarget --force sample_data/wave_figure8.c3d --robot nao --upper-body -o out/wave_figure8.nao.parquet --report out/wave_figure8.nao.report.json
	$(VENV)/bin/mocaptk physics --force out/wave_figure8.nao.parquet --robot nao --report out/wave_figure8.nao.physics.json
	$(VENV)/bin/mocaptk dynamics --force sample_data/arm_head_exercise.mediapipe.json --arm left --camera 900 900 640 360 --image-size 1280 720 -o out/arm_head_exercise.left_arm_torques.csv --rrd out/arm_head_exercise.left_arm_torques.rrd
	@echo "demo outputs in $(OUT)/ and out/"

## test: install what the tests need and run them
test: install-test
	$(PY) -m pytest -q

## bench: print the speed and gap-filling accuracy figures
bench: install-test
	$(PY) tests/benchmarks/run.py

## bench-instructions: the batch engine's overhead in instructions (valgrind; 15-40 min)
bench-instructions: install-test
	$(PY) tests/benchmarks/batch_instructions.py

## fuzz: mutants of real files in every format through the readers (N of them)
N ?= 20000
fuzz: install-test
	$(PY) tests/fuzz/run.py --n $(N)

## samples: regenerate sample_data/ (deterministic)
samples: install
	$(PY) sample_data/make_samples.py

clean:
	rm -rf build dist out .pytest_cache .hypothesis
