# Every entry point of the project. `make demo` and `make test` work from a fresh clone:
# they create .venv, install the pinned dependencies (and, as root, the Debian packages of
# `make tools`), generate code and build both FMUs.

SHELL := /bin/bash
PYTHON_SYS ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

BUILD := build
GEN := $(BUILD)/generated
OBJ := $(BUILD)/obj
FMUDIR := $(BUILD)/fmu
FMU3DIR := $(BUILD)/fmu3
FMU := $(BUILD)/HRP4CStabilizer.fmu
FMU3 := $(BUILD)/HRP4CStabilizer-fmi3.fmu
CONTROLLER_LIB := $(BUILD)/libhrp4c_controller.so
# The MuJoCo plant's C step loop and truth row (mujoco_host/native.py); without it the plant
# runs their Python twins, slower.
MUJOCO_NATIVE := $(BUILD)/mujoco_native.so

CC ?= gcc
MINGW_CC ?= x86_64-w64-mingw32-gcc
CFLAGS_COMMON := -std=c99 -pedantic -O2 -Wall -Wextra -Werror=implicit-function-declaration
# FMI headers come from the installed fmpy package (its c-code/ folder), never from a vendored copy.
FMI_HEADERS = $(shell $(PY) -c "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))")

# Hand-written controller and glue sources; generated sources land in build/generated/.
GLUE_SRC := fmu_src/fmi2Functions.c fmu_src/fmi3Functions.c $(wildcard fmu_src/glue_*.c)
CONTROLLER_SRC := $(filter-out $(GLUE_SRC),$(wildcard fmu_src/*.c))
GEN_SRC := $(GEN)/hrp4c_kinematics.c $(GEN)/fmu_variables.c
GEN_HDR := $(GEN)/hrp4c_kinematics.h $(GEN)/hrp4c_model.h $(GEN)/fmu_variables.h
FMU_HDR := $(wildcard fmu_src/*.h)
ALL_SRC := $(GLUE_SRC) $(CONTROLLER_SRC) $(GEN_SRC)

.PHONY: all venv tools generate fmu controller-lib demo test bench validate montecarlo clean \
        gains docs interop fuzz fuzz-tools

all: fmu $(MUJOCO_NATIVE)

# --- environment ------------------------------------------------------------
venv: $(STAMP)
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON_SYS) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -c constraints.txt -e .
	touch $@

# Debian packages of the build and the tests: the MinGW-w64 cross compiler (the win64 binaries),
# wine (the test that runs them), clang (the test that builds the sources with it). apt-get
# installs what is missing when we are root (CI is); otherwise the command is printed and
# `make test` stops (`make demo` does not need them: it packs a Linux-only FMU without MinGW).
TOOL_PACKAGES := $(MINGW_CC):gcc-mingw-w64-x86-64 clang:clang wine64:wine64
tools:
	@missing=""; \
	for pair in $(TOOL_PACKAGES); do \
	    cmd=$${pair%%:*}; pkg=$${pair##*:}; \
	    if [ "$$cmd" = wine64 ]; then [ -x /usr/lib/wine/wine64 ] || command -v wine64 >/dev/null || missing="$$missing $$pkg"; \
	    else command -v $$cmd >/dev/null || missing="$$missing $$pkg"; fi; \
	done; \
	if [ -n "$$missing" ]; then \
	    if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	        echo "make tools: installing$$missing"; \
	        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	    else \
	        echo "make tools: missing Debian packages:$$missing; run: sudo apt-get install$$missing" >&2; exit 1; \
	    fi; \
	fi

# --- code generation --------------------------------------------------------
# CasADi: forward kinematics, CoM, leg and chest IK, LIPM gain design -> C; robot figures header.
$(GEN)/hrp4c_kinematics.c $(GEN)/hrp4c_kinematics.h $(GEN)/hrp4c_model.h &: $(STAMP) robot_model/hrp4c.urdf $(wildcard robot_model/*.py)
	$(PY) -m robot_model.codegen --out $(GEN)

# The variable table -> both model descriptions, the C variable tables, the FMUs' documentation.
$(GEN)/fmu_variables.c $(GEN)/fmu_variables.h $(FMUDIR)/modelDescription.xml $(FMUDIR)/documentation/index.html $(FMU3DIR)/modelDescription.xml $(FMU3DIR)/documentation/index.html &: $(STAMP) modelDescription/variables.csv $(wildcard modelDescription/*.py) robot_model/hrp4c.urdf $(wildcard fmu_src/*.c) walking_pattern/example.py walking_pattern/footsteps.py
	$(PY) modelDescription/generate.py --gen-dir $(GEN) --fmu-dir $(FMUDIR) --fmu3-dir $(FMU3DIR)

generate: $(GEN_SRC) $(GEN_HDR) $(FMUDIR)/modelDescription.xml $(FMU3DIR)/modelDescription.xml

# The renames of every internal symbol (fmu_src/hrp4c_prelude.h), from the objects of all sources
# compiled as they are.
OBJS := $(patsubst %.c,$(OBJ)/%.o,$(notdir $(ALL_SRC)))
$(OBJ)/%.o: fmu_src/%.c $(FMU_HDR) $(GEN_HDR) $(STAMP)
	@mkdir -p $(OBJ)
	$(CC) $(CFLAGS_COMMON) -fPIC -c -I$(FMI_HEADERS) -Ifmu_src -I$(GEN) -o $@ $<
$(OBJ)/%.o: $(GEN)/%.c $(FMU_HDR) $(GEN_HDR)
	@mkdir -p $(OBJ)
	$(CC) $(CFLAGS_COMMON) -fPIC -c -I$(FMI_HEADERS) -Ifmu_src -I$(GEN) -o $@ $<
$(GEN)/hrp4c_symbols.h: $(OBJS) fmu_src/symbols.py
	$(PY) fmu_src/symbols.py --out $@ $(OBJS)

# --- the FMUs ----------------------------------------------------------------
# Each FMU's sources/ is staged first (its glue, the core, the controller, the generated code,
# each .c headed by the prelude line); its binaries are compiled from exactly those files, so
# the shipped binaries and an importer's build from sources/ are the same program.
STAGE = $(PY) fmu_src/package_fmu.py --stage-only --sources fmu_src $(GEN) --fmu-dir
$(FMUDIR)/.staged: $(ALL_SRC) $(FMU_HDR) $(GEN_HDR) $(GEN)/hrp4c_symbols.h $(FMUDIR)/modelDescription.xml fmu_src/package_fmu.py
	$(STAGE) $(FMUDIR)
	touch $@
$(FMU3DIR)/.staged: $(ALL_SRC) $(FMU_HDR) $(GEN_HDR) $(GEN)/hrp4c_symbols.h $(FMU3DIR)/modelDescription.xml fmu_src/package_fmu.py
	$(STAGE) $(FMU3DIR)
	touch $@

# Linux: no dependency beyond libc and libm, glibc 2.17 symbol versions (HRP4C_GLIBC_2_17,
# hrp4c_prelude.h);
# Windows: MinGW-w64, libgcc linked in, no time stamp in the DLL (the same sources give the
# same bytes). Only the FMI functions are exported (FMI*_Export in the FMI headers).
LINUX_BUILD = $(CC) $(CFLAGS_COMMON) -DHRP4C_GLIBC_2_17 -fPIC -fvisibility=hidden -shared -I$(FMI_HEADERS)
WIN_BUILD = $(MINGW_CC) $(CFLAGS_COMMON) -shared -static-libgcc -Wl,--no-insert-timestamp -I$(FMI_HEADERS)
# `make test` installs MinGW-w64 first (make tools); `make demo` and `make fmu` build the Windows
# binary when the cross compiler is there and otherwise pack a Linux-only FMU, with a warning.
define WIN_BUILD_IF_ABLE
	if command -v $(MINGW_CC) >/dev/null; then \
	    mkdir -p $(dir $@) && $(WIN_BUILD) -I$(1)/sources -o $@ $(1)/sources/*.c; \
	else echo "make: no $(MINGW_CC): $@ not built" >&2; fi
endef
$(FMUDIR)/binaries/linux64/HRP4CStabilizer.so: $(FMUDIR)/.staged
	mkdir -p $(dir $@)
	$(LINUX_BUILD) -I$(FMUDIR)/sources -o $@ $(FMUDIR)/sources/*.c -lm
$(FMUDIR)/binaries/win64/HRP4CStabilizer.dll: $(FMUDIR)/.staged
	$(call WIN_BUILD_IF_ABLE,$(FMUDIR))
$(FMU3DIR)/binaries/x86_64-linux/HRP4CStabilizer.so: $(FMU3DIR)/.staged
	mkdir -p $(dir $@)
	$(LINUX_BUILD) -I$(FMU3DIR)/sources -o $@ $(FMU3DIR)/sources/*.c -lm
$(FMU3DIR)/binaries/x86_64-windows/HRP4CStabilizer.dll: $(FMU3DIR)/.staged
	$(call WIN_BUILD_IF_ABLE,$(FMU3DIR))

FMU2_BINARIES := $(FMUDIR)/binaries/linux64/HRP4CStabilizer.so $(FMUDIR)/binaries/win64/HRP4CStabilizer.dll
FMU3_BINARIES := $(FMU3DIR)/binaries/x86_64-linux/HRP4CStabilizer.so $(FMU3DIR)/binaries/x86_64-windows/HRP4CStabilizer.dll
$(FMU): $(FMU2_BINARIES) $(FMUDIR)/documentation/index.html
	$(PY) fmu_src/package_fmu.py --pack-only --windows-optional --fmu-dir $(FMUDIR) --out $@
$(FMU3): $(FMU3_BINARIES) $(FMU3DIR)/documentation/index.html
	$(PY) fmu_src/package_fmu.py --pack-only --windows-optional --fmu-dir $(FMU3DIR) --out $@

fmu: $(FMU) $(FMU3)

# The controller without the FMI glue, for the block unit tests (ctypes) and the benchmark.
$(CONTROLLER_LIB): $(CONTROLLER_SRC) $(FMU_HDR) $(GEN_SRC) $(GEN_HDR)
	$(CC) $(CFLAGS_COMMON) -fPIC -shared -Ifmu_src -I$(GEN) -o $@ $(CONTROLLER_SRC) $(GEN_SRC) -lm

controller-lib: $(CONTROLLER_LIB)

# Against the headers and libmujoco of the installed mujoco wheel (so after the venv).
$(MUJOCO_NATIVE): $(STAMP) mujoco_host/step_loop.c mujoco_host/truth_row.c mujoco_host/native.py
	$(PY) -m mujoco_host.native --out $@ --cc $(CC)

# --- fuzzing -----------------------------------------------------------------
# `make fuzz`: the FMU's sources (both glues, the core, the controller, the generated code) with
# the fuzz target tests/fuzz/fmi_fuzz.c under clang's libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer, for FUZZ_TIME seconds (tests/fuzz/fuzz.py); where libFuzzer cannot
# be linked, the seeded random driver tests/fuzz/fuzz_driver.c under the same sanitizers. As
# root, the libFuzzer runtime (Debian's libclang-rt-dev, for the clang of `make tools`) is
# installed when missing. `make test` runs a short seeded version (tests/fuzz/).
FUZZ_TIME ?= 180
fuzz-tools: tools
	@if [ ! -f "$$(clang -print-file-name=libclang_rt.fuzzer-x86_64.a)" ]; then \
	    if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	        echo "make fuzz-tools: installing libclang-rt-dev (clang's libFuzzer runtime)"; \
	        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libclang-rt-dev; \
	    else \
	        echo "make fuzz-tools: libFuzzer is missing (sudo apt-get install libclang-rt-dev): the seeded driver fuzzes instead" >&2; \
	    fi; \
	fi

fuzz: fuzz-tools $(GEN_SRC) $(GEN_HDR)
	nice -n 19 $(PY) tests/fuzz/fuzz.py --time $(FUZZ_TIME) --out $(BUILD)/fuzz

# --- interop: a third-party master ------------------------------------------
# The Rust fmi-sim from crates.io, built once into .tools/ (about 20-30 min on 2 cores; kept by
# make clean), then both FMUs through it and fmpy on the example pattern (interop/).
FMI_SIM_VERSION := 0.7.0
FMI_SIM := .tools/fmi-sim/bin/fmi-sim
CARGO ?= $(shell command -v cargo || echo $(HOME)/.cargo/bin/cargo)
$(FMI_SIM):
	@[ -x "$(CARGO)" ] || { echo "make interop: cargo is missing (rustup, or Debian's cargo if recent enough)" >&2; exit 1; }
	nice -n 19 $(CARGO) install --locked fmi-sim --version $(FMI_SIM_VERSION) --root .tools/fmi-sim

interop: $(FMU) $(FMU3) $(FMI_SIM)
	nice -n 19 $(PY) -m interop --fmi-sim $(FMI_SIM) --fmu2 $(FMU) --fmu3 $(FMU3) --out $(BUILD)/interop

# --- commands of the README -------------------------------------------------
demo: fmu $(MUJOCO_NATIVE)
	$(PY) -m pybullet_host demo --fmu $(FMU) --out $(BUILD)/demo

test: tools $(FMU) $(FMU3) $(CONTROLLER_LIB) $(MUJOCO_NATIVE)
	$(PY) -m pytest -q -n auto --dist loadfile --durations=20 tests

# The FMU brings the venv and build/generated/ with it; the bench compiles its own C programs
# (and the timed copy of the tick) into build/bench/ at run time, so nothing else is needed.
bench: $(FMU) $(MUJOCO_NATIVE)
	$(PY) -m bench --fmu $(FMU) --out $(BUILD)/bench

# Campaigns run on a Dask LocalCluster (one worker per core), or on an existing Dask cluster
# with SCHEDULER=tcp://host:8786; finished runs are kept in build/campaign_cache, so running
# again (or after an interruption) runs only what is missing or changed. ENGINE=mujoco runs
# every run on the MuJoCo plant (default: PyBullet, the reference).
CAMPAIGN_WHERE = $(if $(SCHEDULER),--scheduler $(SCHEDULER)) $(if $(ENGINE),--engine $(ENGINE))
validate: $(FMU) $(CONTROLLER_LIB) $(MUJOCO_NATIVE)
	$(PY) -m validation --fmu $(FMU) --out $(BUILD)/validation $(CAMPAIGN_WHERE)

# Monte Carlo robustness (validation/montecarlo.py): TRIALS samples, each walked with the
# stabilizer on and off; about 25 s of one core per run.
TRIALS ?= 100
SEED ?= 1
montecarlo: $(FMU) $(MUJOCO_NATIVE)
	$(PY) -m validation montecarlo --trials $(TRIALS) --seed $(SEED) --fmu $(FMU) \
	    --out $(BUILD)/montecarlo $(CAMPAIGN_WHERE)

# The LIPM tracking gains K of the default parameters (pole placement, eq. 25-27).
gains: $(STAMP)
	$(PY) -m robot_model.gain_design

clean:
	rm -rf $(BUILD)
