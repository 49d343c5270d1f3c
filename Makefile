# Every entry point of the project. `make demo` and `make test` work from a fresh clone:
# they create .venv, install the pinned dependencies, generate code and build the FMU.

SHELL := /bin/bash
PYTHON_SYS ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

BUILD := build
GEN := $(BUILD)/generated
FMUDIR := $(BUILD)/fmu
FMU := $(BUILD)/HRP4CStabilizer.fmu
CONTROLLER_LIB := $(BUILD)/libhrp4c_controller.so

CC ?= gcc
CFLAGS_COMMON := -std=c99 -O2 -Wall -Wextra -Werror=implicit-function-declaration -fPIC
# FMI headers come from the installed fmpy package (its c-code/ folder), never from a vendored copy.
FMI_HEADERS = $(shell $(PY) -c "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))")

# Hand-written controller and glue sources; generated sources land in build/generated/.
CONTROLLER_SRC := $(filter-out fmu_src/fmi2Functions.c,$(wildcard fmu_src/*.c))
GLUE_SRC := fmu_src/fmi2Functions.c
GEN_SRC := $(GEN)/hrp4c_kinematics.c $(GEN)/fmu_variables.c
GEN_HDR := $(GEN)/hrp4c_kinematics.h $(GEN)/hrp4c_model.h $(GEN)/fmu_variables.h
FMU_HDR := $(wildcard fmu_src/*.h)

.PHONY: all venv generate fmu controller-lib demo test bench validate clean gains docs

all: fmu

# --- environment ------------------------------------------------------------
venv: $(STAMP)
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON_SYS) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -c constraints.txt -e .
	touch $@

# --- code generation --------------------------------------------------------
# CasADi: forward kinematics, CoM, leg and chest IK, LIPM gain design -> C; robot figures header.
$(GEN)/hrp4c_kinematics.c $(GEN)/hrp4c_kinematics.h $(GEN)/hrp4c_model.h &: $(STAMP) robot_model/hrp4c.urdf $(wildcard robot_model/*.py)
	$(PY) -m robot_model.codegen --out $(GEN)

# The variable table -> modelDescription.xml, the C variable tables, the FMU documentation.
$(GEN)/fmu_variables.c $(GEN)/fmu_variables.h $(FMUDIR)/modelDescription.xml $(FMUDIR)/documentation/index.html &: $(STAMP) modelDescription/variables.csv $(wildcard modelDescription/*.py) robot_model/hrp4c.urdf $(wildcard fmu_src/*.c)
	$(PY) modelDescription/generate.py --gen-dir $(GEN) --fmu-dir $(FMUDIR)

generate: $(GEN_SRC) $(GEN_HDR) $(FMUDIR)/modelDescription.xml

# --- the FMU ----------------------------------------------------------------
$(FMUDIR)/binaries/linux64/HRP4CStabilizer.so: $(CONTROLLER_SRC) $(GLUE_SRC) $(FMU_HDR) $(GEN_SRC) $(GEN_HDR)
	mkdir -p $(dir $@)
	$(CC) $(CFLAGS_COMMON) -fvisibility=hidden -shared -I$(FMI_HEADERS) -Ifmu_src -I$(GEN) \
	    -o $@ $(GLUE_SRC) $(CONTROLLER_SRC) $(GEN_SRC) -lm

$(FMU): $(FMUDIR)/binaries/linux64/HRP4CStabilizer.so $(FMUDIR)/modelDescription.xml $(FMUDIR)/documentation/index.html
	$(PY) fmu_src/package_fmu.py --fmu-dir $(FMUDIR) --sources fmu_src $(GEN) --out $@

fmu: $(FMU)

# The controller without the FMI glue, for the block unit tests (ctypes) and the benchmark.
$(CONTROLLER_LIB): $(CONTROLLER_SRC) $(FMU_HDR) $(GEN_SRC) $(GEN_HDR)
	$(CC) $(CFLAGS_COMMON) -shared -Ifmu_src -I$(GEN) -o $@ $(CONTROLLER_SRC) $(GEN_SRC) -lm

controller-lib: $(CONTROLLER_LIB)

# --- commands of the README -------------------------------------------------
demo: $(FMU)
	$(PY) -m pybullet_host demo --fmu $(FMU) --out $(BUILD)/demo

test: $(FMU) $(CONTROLLER_LIB)
	$(PY) -m pytest -q tests

# The FMU brings the venv and build/generated/ with it; the bench compiles its own C programs
# (and the timed copy of the tick) into build/bench/ at run time, so nothing else is needed.
bench: $(FMU)
	$(PY) -m bench --fmu $(FMU) --out $(BUILD)/bench

validate: $(FMU) $(CONTROLLER_LIB)
	$(PY) -m validation --fmu $(FMU) --out $(BUILD)/validation

# The LIPM tracking gains K of the default parameters (pole placement, eq. 25-27).
gains: $(STAMP)
	$(PY) -m robot_model.gain_design

clean:
	rm -rf $(BUILD)
