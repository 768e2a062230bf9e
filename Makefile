# cylstab — build, test, install, benchmark and the default regime map.
#   make            the libraries build/libcylstab_core.a (generic numerics),
#                   build/libcylstab.a (core + the cylinder), their shared
#                   versions build/libcylstab{,_core}.so.MAJOR and bin/cylstab
#   make deps       install the Debian packages that are missing (run by the
#                   other targets too)
#   make test       build and run the test suite (`make -j2 test`: the test
#                   binaries in parallel, one log each in build/tests/)
#   make test-slow  the long cases, tests/slow/test_*.c, which `make test`
#                   does not run (CI runs both)
#   make python     the Python package build/python/cylstab (import it with
#                   PYTHONPATH=build/python; docs/python.md)
#   make man        the man pages build/man/cylstab.1, cylstab-VERB.1
#   make install    PREFIX=/usr/local DESTDIR= : bin, lib, include, pkg-config
#                   files, man pages, docs and their figures, share/cylstab
#                   (default.ini, the gnuplot scripts), the Python package
#                   (PYTHONDIR);  make uninstall  removes them
#   make map        the default regime map: results/map.csv, results/mode_map.png
#   make chart      the default regime chart over (nu, Jy): results/chart.csv,
#                   results/regime_chart.png
#   make mpi        bin/cylstab-mpi, a map's grid over the ranks of an MPI job
#                   (Open MPI, which `make mpi-deps` installs: for this target
#                   only; `make test` runs its tests when mpicc and mpirun are
#                   there)
#   make bench      benchmarks
#   make asan       the test suite under AddressSanitizer/UBSan (build-asan/)
#   make fuzz       every input reader under libFuzzer with ASan/UBSan, FUZZ_S
#                   seconds each (default 60), from its committed corpus
#   make fuzz-regress  the committed fuzz corpus once (crashes found stay fixed)
#   make fuzz-cli   every verb's argument lists mutated at random (seeded),
#                   run by the tool and its ASan/UBSan build, FUZZ_CLI_S
#                   seconds (default 60): signals, exit codes, files left,
#                   sanitizer reports, runs over FUZZ_CLI_T seconds
#   make tsan       the threaded verbs under ThreadSanitizer (build-tsan/)
#   make valgrind   the CLI tests with the tool under memcheck, zero errors
#
# CC, CFLAGS, CPPFLAGS and LDFLAGS on the command line are the user's: the
# flags the build needs (-std=c11, -Iinclude, -fopenmp, the warnings) are
# kept apart in ALL_CFLAGS / ALL_CPPFLAGS / ALL_LDFLAGS, so `make CFLAGS=-O0`
# or `make CC=clang` change only what they name. CI=true adds -Werror.

CFLAGS  ?= -O2 -g
WARN    := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes \
           -Wmissing-prototypes
ifeq ($(CI),true)
WARN    += -Werror
endif
# SANITIZE: instrumentation added to compiling and linking alike (make asan).
SANITIZE ?=
ALL_CPPFLAGS = -Iinclude -D_POSIX_C_SOURCE=200809L -MMD -MP $(CPPFLAGS)
ALL_CFLAGS   = -std=c11 $(WARN) -fopenmp $(SANITIZE) $(CFLAGS)
ALL_LDFLAGS  = -fopenmp $(SANITIZE) $(LDFLAGS)
LDLIBS_CORE := -lsundials_kinsol -lsundials_cvode \
           -lsundials_sunnonlinsolfixedpoint -lsundials_sunlinsoldense \
           -lsundials_sunmatrixdense -lsundials_nvecserial -llapacke -lopenblas -lfftw3 -lm
# the cylinder reads INI files (inih) and fits with NLopt; cJSON is the
# tool's (and the tests')
LDLIBS_CYL  := -linih -lnlopt
LDLIBS  := $(LDLIBS_CORE) $(LDLIBS_CYL) -lcjson

# The version: include/cylstab/version.h is its only source.
VERSION_H := include/cylstab/version.h
version_part = $(shell sed -n 's/^\#define CYLSTAB_VERSION_$(1) \([0-9]*\).*/\1/p' $(VERSION_H))
V_MAJOR := $(call version_part,MAJOR)
V_MINOR := $(call version_part,MINOR)
V_PATCH := $(call version_part,PATCH)
VERSION := $(V_MAJOR).$(V_MINOR).$(V_PATCH)

BUILD   ?= build
CORE_SRC:= $(wildcard src/core/*.c)
CYL_SRC := $(wildcard src/cylinder/*.c)
CLI_SRC := $(wildcard src/cli/*.c)
CORE_TEST_SRC := $(wildcard tests/core/test_*.c)
TEST_SRC:= $(wildcard tests/test_*.c)
SLOW_SRC:= $(wildcard tests/slow/test_*.c)
BENCH_SRC:= $(wildcard tests/bench_*.c)
CORE_OBJ:= $(CORE_SRC:%.c=$(BUILD)/%.o)
CYL_OBJ := $(CYL_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/%.o)
CORE_PIC:= $(CORE_SRC:%.c=$(BUILD)/pic/%.o)
CYL_PIC := $(CYL_SRC:%.c=$(BUILD)/pic/%.o)
CORE_TESTS := $(CORE_TEST_SRC:tests/core/%.c=$(BUILD)/tests/core/%)
TESTS   := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
SLOW_TESTS := $(SLOW_SRC:tests/%.c=$(BUILD)/tests/%)
BENCHES := $(BENCH_SRC:tests/%.c=$(BUILD)/tests/%)
CORE_LIB:= $(BUILD)/libcylstab_core.a
LIB     := $(BUILD)/libcylstab.a
# Shared libraries: real name .so.MAJOR.MINOR.PATCH, soname .so.MAJOR.
CORE_SO := $(BUILD)/libcylstab_core.so.$(VERSION)
SO      := $(BUILD)/libcylstab.so.$(VERSION)
BIN     := bin/cylstab

.PHONY: all deps mpi-deps mpi python test test-slow tests-build man install uninstall \
        map chart bench asan fuzz-cli clean format FORCE
.SECONDARY:
all: $(BIN) $(CORE_LIB) $(LIB) $(CORE_SO) $(SO)

deps:
	@sh mk/deps.sh

mpi-deps:
	@sh mk/deps.sh mpi

# The headers (and tools) the build needs; when one is missing, every build
# target runs `make deps` first, so that on a fresh machine `make test` and
# `make map` need nothing typed before them.
NEEDED := /usr/include/cvode/cvode.h /usr/include/kinsol/kinsol.h \
          /usr/include/lapacke.h /usr/include/ini.h /usr/include/cmocka.h \
          /usr/include/cjson/cJSON.h /usr/include/fftw3.h /usr/include/nlopt.h /usr/bin/gnuplot /usr/bin/help2man \
          /usr/bin/groff /usr/bin/pkg-config /usr/bin/python3 \
          /usr/lib/python3/dist-packages/numpy/__init__.py \
          /usr/lib/python3/dist-packages/pytest/__init__.py \
          /usr/lib/python3/dist-packages/matplotlib/__init__.py
MISSING := $(filter-out $(wildcard $(NEEDED)),$(NEEDED))
ifneq ($(MISSING),)
DEPS_FIRST := deps
endif

$(BUILD)/%.o: %.c | $(DEPS_FIRST)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) -c $< -o $@

# The objects of the shared libraries: position-independent, built apart so
# that the static archives and the tool keep the non-PIC code.
$(BUILD)/pic/%.o: %.c | $(DEPS_FIRST)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) -fPIC -c $< -o $@

# The core alone, and the whole library (core and cylinder); each archive
# is written anew so that it never keeps a member whose source is gone.
$(CORE_LIB): $(CORE_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

$(LIB): $(CORE_OBJ) $(CYL_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

# The shared libraries, each with its soname and the two links a linker and
# a loader look for (libX.so -> libX.so.MAJOR -> libX.so.MAJOR.MINOR.PATCH);
# they record their own dependencies, so `-lcylstab` alone links.
$(BUILD)/lib%.so.$(VERSION):
	@mkdir -p $(dir $@)
	$(CC) -shared -Wl,-soname,lib$*.so.$(V_MAJOR) $(ALL_LDFLAGS) $(filter %.o,$^) \
	  $(SO_LIBS) -o $@
	ln -sf lib$*.so.$(VERSION) $(BUILD)/lib$*.so.$(V_MAJOR)
	ln -sf lib$*.so.$(V_MAJOR) $(BUILD)/lib$*.so
$(CORE_SO): $(CORE_PIC)
$(CORE_SO): SO_LIBS := $(LDLIBS_CORE)
$(SO): $(CORE_PIC) $(CYL_PIC)
$(SO): SO_LIBS := $(LDLIBS_CORE) $(LDLIBS_CYL)

$(BIN): $(CLI_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) $(CLI_OBJ) $(LIB) $(LDLIBS) -o $@

# ---- the Python package (docs/python.md) ----
# build/python/cylstab: the package (python/cylstab/*.py) and _cylstab.so,
# the tool's verbs (the CLI's objects, position-independent, but main)
# behind a flat entry for ctypes (python/cylstab_py.c), linked against
# libcylstab.so. The build tree's copy finds the library in build/ (its
# rpath $ORIGIN/../..); `make install` links another for the installed
# tree (PY_RPATH, from PYTHONDIR to LIBDIR). PYTHONPATH=build/python
# imports it from the build tree.
PY_BUILD := $(BUILD)/python/cylstab
PY_SRC   := $(wildcard python/cylstab/*.py)
PY_FILES := $(PY_SRC:python/cylstab/%=$(PY_BUILD)/%)
CLI_PIC  := $(patsubst %.c,$(BUILD)/pic/%.o,$(filter-out src/cli/main.c,$(CLI_SRC))) \
            $(BUILD)/pic/python/cylstab_py.o
PY_SO    := $(PY_BUILD)/_cylstab.so
PY_LINK   = $(CC) -shared -Wl,-z,defs $(ALL_LDFLAGS) $(CLI_PIC) -L$(BUILD) -lcylstab -lcjson -lm

$(BUILD)/pic/python/%.o: ALL_CPPFLAGS += -Isrc/cli

python: $(PY_SO) $(PY_FILES)

$(PY_BUILD)/%.py: python/cylstab/%.py
	@mkdir -p $(dir $@)
	cp $< $@

$(PY_SO): $(CLI_PIC) $(SO)
	@mkdir -p $(dir $@)
	$(PY_LINK) -Wl,-rpath,'$$ORIGIN/../..' -o $@

# ---- the MPI tool ----
# src/mpi/ compiled with Open MPI's wrapper (told to use $(CC)), linked with
# the CLI but its main and with the library. Nothing else includes MPI
# (tests/layers.sh); the default build does not need it.
MPICC   ?= mpicc
MPI_SRC := $(wildcard src/mpi/*.c)
MPI_OBJ := $(MPI_SRC:%.c=$(BUILD)/%.o)
MPI_BIN ?= bin/cylstab-mpi
CLI_LIB_OBJ = $(filter-out $(BUILD)/src/cli/main.o,$(CLI_OBJ))
HAVE_MPI := $(shell command -v $(MPICC) >/dev/null 2>&1 && \
                    command -v mpirun >/dev/null 2>&1 && echo yes)
ifneq ($(HAVE_MPI),yes)
MPI_DEPS_FIRST := mpi-deps
endif

$(BUILD)/src/mpi/%.o: src/mpi/%.c | $(DEPS_FIRST) $(MPI_DEPS_FIRST)
	@mkdir -p $(dir $@)
	OMPI_CC="$(CC)" $(MPICC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) -c $< -o $@

$(MPI_BIN): $(MPI_OBJ) $(CLI_LIB_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	OMPI_CC="$(CC)" $(MPICC) $(ALL_LDFLAGS) $(MPI_OBJ) $(CLI_LIB_OBJ) $(LIB) \
	  $(LDLIBS) -o $@

mpi: $(MPI_BIN)

# With Open MPI on the machine the suite builds the MPI tool too and runs
# its tests (tests/test_cli_mpi.c, told where it is by CYLSTAB_MPI_BIN);
# without it they are skipped, saying "no MPI" (under CI=true they fail:
# .ci/run installs Open MPI).
ifeq ($(HAVE_MPI),yes)
TEST_MPI := $(MPI_BIN)
endif

# The core's tests link against the core alone: the linker proves that the
# generic numerics need nothing of the cylinder.
$(BUILD)/tests/core/%: $(BUILD)/tests/core/%.o $(CORE_LIB)
	$(CC) $(ALL_LDFLAGS) $< $(CORE_LIB) $(LDLIBS_CORE) -lcmocka -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(LIB)
	$(CC) $(ALL_LDFLAGS) $< $(LIB) $(LDLIBS) -lcmocka -o $@

# ---- the test suite ----
# One log per test binary or check, each its own target, so that `make -j2
# test` runs them side by side; tests/run_one.sh never fails the target (the
# status is in the log), tests/summary.sh prints a line per log, the log of
# every failure, and "N passed, N failed" over all of them. The CLI tests
# run the tool under test, $(BIN) (CYLSTAB_BIN). make starts the logs in
# this order: the longest (LONG_LOGS: most wall time, the MPI jobs wait on
# mpirun more than they compute) first, then the cylinder's and the tool's,
# then the core's. PYTHON is the interpreter of the strict CSV and JSON
# reader (tests/check_output.py): the system's, which `make deps` installs
# (a python3 found first on PATH may be a wrapper costing half a second a
# start).
TEST_BINS := $(TESTS) $(CORE_TESTS)
CHECK_LOGS := $(BUILD)/tests/layers.log $(BUILD)/tests/tree.log \
              $(BUILD)/tests/man.log $(BUILD)/tests/example.log \
              $(BUILD)/tests/fuzz_cli_self.log
LONG_LOGS := $(BUILD)/tests/test_cli_mpi.log $(BUILD)/tests/test_cli_grid.log
# the Python package's tests (pytest, tests/python), started first with
# the longest
PY_LOG := $(BUILD)/tests/python.log
TEST_LOGS := $(PY_LOG) $(filter $(LONG_LOGS),$(TEST_BINS:=.log)) \
             $(filter-out $(LONG_LOGS),$(TEST_BINS:=.log)) $(CHECK_LOGS)
PYTHON  ?= /usr/bin/python3
RUN_ONE = CYLSTAB_BIN=$(BIN) CYLSTAB_MPI_BIN=$(TEST_MPI) \
          CYLSTAB_PYTHON=$(PYTHON) sh tests/run_one.sh

test: $(TEST_LOGS)
	@sh tests/summary.sh $^

tests-build: $(BIN) $(TEST_MPI) $(TEST_BINS) $(SLOW_TESTS)

$(BUILD)/tests/%.log: $(BUILD)/tests/% $(BIN) FORCE
	@$(RUN_ONE) $@ $<

$(BUILD)/tests/test_cli_mpi.log $(BUILD)/tests/slow/test_cli_mpi.log: $(TEST_MPI)

# pytest on the package in the build tree (PYTHONPATH), against the tool
# (CYLSTAB_BIN); -p no:cacheprovider: nothing written into the tree
# Under make asan the interpreter, not instrumented, starts with the
# sanitizer's runtime preloaded (it must come first), without leak reports
# (the interpreter's own at exit) and without the quarantine of freed
# memory (which the leak test's resident size would count).
PY_SAN_ENV = $(if $(findstring address,$(SANITIZE)),LD_PRELOAD=$$($(CC) \
  -print-file-name=libasan.so) ASAN_OPTIONS=detect_leaks=0:quarantine_size_mb=0)
$(PY_LOG): python $(BIN) FORCE
	@$(PY_SAN_ENV) PYTHONPATH=$(abspath $(BUILD)/python) $(RUN_ONE) $@ \
	  $(PYTHON) -m pytest -q -p no:cacheprovider tests/python

$(BUILD)/tests/layers.log: FORCE
	@mkdir -p $(dir $@)
	@$(RUN_ONE) $@ sh tests/layers.sh

# The detector of make fuzz-cli on stand-ins that misbehave one way each.
$(BUILD)/tests/fuzz_cli_self.log: FORCE
	@mkdir -p $(dir $@)
	@$(RUN_ONE) $@ $(PYTHON) tests/fuzz/cli_fuzz.py --self-test \
	  --work $(BUILD)/tests/fuzz-cli-self

# The tree points only inside itself (no path outside it, no issue
# numbers); the umbrella header includes every public header, each compiles
# alone; the version agrees everywhere.
$(BUILD)/tests/tree.log: $(BIN) FORCE
	@$(RUN_ONE) $@ sh tests/tree.sh $(CC)

$(BUILD)/tests/man.log: $(BUILD)/man/.stamp FORCE
	@$(RUN_ONE) $@ sh tests/man.sh $(BUILD)/man

# The example, built with pkg-config against an installed tree and run.
STAGE := $(abspath $(BUILD)/stage)
$(BUILD)/tests/example.log: $(BUILD)/stage/.stamp FORCE
	@CC="$(CC)" SANITIZE="$(SANITIZE)" $(RUN_ONE) $@ sh tests/example.sh \
	  $(STAGE) /usr $(BUILD)/examples

$(BUILD)/stage/.stamp: all $(BUILD)/man/.stamp
	rm -rf $(BUILD)/stage
	$(MAKE) --no-print-directory install DESTDIR=$(STAGE) PREFIX=/usr >/dev/null
	@touch $@

# The slow cases: each tests/slow/test_X.c is a binary of its own (the
# long cases of tests/test_X.c, with the same helpers), run here and never
# by `make test`, so that no case of either reports itself skipped.
test-slow: $(SLOW_TESTS:=.log)
	@sh tests/summary.sh $^

FORCE:

# ---- man pages: generated from the --help texts (help2man), one for the
# tool and one per verb that `cylstab --help` lists ----
man: $(BUILD)/man/.stamp
$(BUILD)/man/.stamp: $(BIN) mk/man.sh | $(DEPS_FIRST)
	sh mk/man.sh $(BIN) $(BUILD)/man
	@touch $@

# ---- install ----
# DATADIR holds what a user copies and edits: default.ini (every parameter
# with its default) and the gnuplot scripts of plots/.
PREFIX     ?= /usr/local
DESTDIR    ?=
BINDIR     ?= $(PREFIX)/bin
LIBDIR     ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
MANDIR     ?= $(PREFIX)/share/man
DOCDIR     ?= $(PREFIX)/share/doc/cylstab
DATADIR    ?= $(PREFIX)/share/cylstab
PCDIR      ?= $(LIBDIR)/pkgconfig
PC_FILES   := $(BUILD)/cylstab.pc $(BUILD)/cylstab_core.pc

# The .pc files find the tree from where they lie (${pcfiledir}) when
# PCDIR, LIBDIR and INCLUDEDIR are under PREFIX (the defaults), so that a
# staged install (DESTDIR) or a copied tree needs no more than
# PKG_CONFIG_PATH; a folder outside PREFIX is written as it is.
pc_space  := $(eval) $(eval)
pc_up      = $(subst $(pc_space),/,$(patsubst %,..,$(subst /, ,$(patsubst $(PREFIX)/%,%,$(PCDIR)))))
PC_PREFIX  = $(if $(filter $(PREFIX)/%,$(PCDIR)),$${pcfiledir}/$(pc_up),$(PREFIX))
pc_dir     = $(if $(filter $(PREFIX)/%,$(1)),$${prefix}/$(patsubst $(PREFIX)/%,%,$(1)),$(1))

$(BUILD)/%.pc: mk/%.pc.in $(VERSION_H) FORCE
	@mkdir -p $(dir $@)
	@sed -e 's|@PREFIX@|$(PC_PREFIX)|; s|@LIBDIR@|$(call pc_dir,$(LIBDIR))|' \
	  -e 's|@INCLUDEDIR@|$(call pc_dir,$(INCLUDEDIR))|; s|@VERSION@|$(VERSION)|' \
	  $< > $@.tmp && mv $@.tmp $@

# The Python package's directory for PREFIX: Debian's own for /usr
# (/usr/lib/python3/dist-packages) and for /usr/local
# (/usr/local/lib/python3.X/dist-packages), both on Debian's sys.path;
# PREFIX/lib/python3.X/site-packages otherwise (then PYTHONPATH names it).
PYTHONDIR ?= $(shell $(PYTHON) mk/pydir.py $(PREFIX))
PY_INST   := $(BUILD)/python-install/_cylstab.so
PY_RPATH   = $(shell $(PYTHON) -c 'import os, sys; print(os.path.relpath(sys.argv[1], sys.argv[2]))' $(LIBDIR) $(PYTHONDIR)/cylstab)

# the installed copy finds libcylstab.so in LIBDIR, relative to itself (so
# that a staged tree, DESTDIR, works where it is)
$(PY_INST): $(CLI_PIC) $(SO) FORCE
	@mkdir -p $(dir $@)
	$(PY_LINK) -Wl,-rpath,'$$ORIGIN/$(PY_RPATH)' -o $@

install: all $(CORE_LIB) man $(PC_FILES) python $(PY_INST)
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PCDIR) \
	  $(DESTDIR)$(INCLUDEDIR)/cylstab/core $(DESTDIR)$(INCLUDEDIR)/cylstab/cylinder \
	  $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(DOCDIR)/docs/figures \
	  $(DESTDIR)$(DATADIR)/plots
	install -m 755 $(BIN) $(DESTDIR)$(BINDIR)/cylstab
	$(if $(wildcard $(MPI_BIN)),install -m 755 $(MPI_BIN) $(DESTDIR)$(BINDIR)/cylstab-mpi)
	install -m 644 $(LIB) $(CORE_LIB) $(DESTDIR)$(LIBDIR)/
	for l in libcylstab libcylstab_core; do \
	  install -m 755 $(BUILD)/$$l.so.$(VERSION) $(DESTDIR)$(LIBDIR)/ && \
	  ln -sf $$l.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$$l.so.$(V_MAJOR) && \
	  ln -sf $$l.so.$(V_MAJOR) $(DESTDIR)$(LIBDIR)/$$l.so || exit 1; \
	done
	install -m 644 include/cylstab.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 include/cylstab/*.h $(DESTDIR)$(INCLUDEDIR)/cylstab/
	install -m 644 include/cylstab/core/*.h $(DESTDIR)$(INCLUDEDIR)/cylstab/core/
	install -m 644 include/cylstab/cylinder/*.h $(DESTDIR)$(INCLUDEDIR)/cylstab/cylinder/
	install -m 644 $(PC_FILES) $(DESTDIR)$(PCDIR)/
	install -m 644 $(BUILD)/man/*.1 $(DESTDIR)$(MANDIR)/man1/
	install -m 644 LICENSE README.md $(DESTDIR)$(DOCDIR)/
	install -m 644 docs/*.md $(DESTDIR)$(DOCDIR)/docs/
	install -m 644 docs/figures/* $(DESTDIR)$(DOCDIR)/docs/figures/
	install -m 644 analyses/default.ini $(DESTDIR)$(DATADIR)/
	install -m 644 plots/*.gp plots/*.awk $(DESTDIR)$(DATADIR)/plots/
	install -d $(DESTDIR)$(PYTHONDIR)/cylstab
	install -m 644 $(PY_FILES) $(DESTDIR)$(PYTHONDIR)/cylstab/
	install -m 755 $(PY_INST) $(DESTDIR)$(PYTHONDIR)/cylstab/_cylstab.so

# Removes what install put there (the man pages: cylstab.1 and every
# cylstab-*.1), then the folders left empty (rmdir -p: a folder that still
# holds something stays, which is no error).
uninstall:
	rm -f $(DESTDIR)$(BINDIR)/cylstab $(DESTDIR)$(BINDIR)/cylstab-mpi
	rm -f $(DESTDIR)$(LIBDIR)/libcylstab.a $(DESTDIR)$(LIBDIR)/libcylstab_core.a
	rm -f $(DESTDIR)$(LIBDIR)/libcylstab.so* $(DESTDIR)$(LIBDIR)/libcylstab_core.so*
	rm -f $(DESTDIR)$(PCDIR)/cylstab.pc $(DESTDIR)$(PCDIR)/cylstab_core.pc
	rm -f $(DESTDIR)$(INCLUDEDIR)/cylstab.h
	rm -rf $(DESTDIR)$(INCLUDEDIR)/cylstab
	rm -f $(DESTDIR)$(MANDIR)/man1/cylstab.1 $(DESTDIR)$(MANDIR)/man1/cylstab-*.1
	rm -rf $(DESTDIR)$(DOCDIR) $(DESTDIR)$(DATADIR)
	rm -rf $(DESTDIR)$(PYTHONDIR)/cylstab
	@for d in $(DESTDIR)$(PCDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(BINDIR) \
	  $(DESTDIR)$(INCLUDEDIR); do \
	  rmdir -p $$d 2>/dev/null || :; \
	done

bench: $(BIN) $(TEST_MPI) $(BENCHES)
	@CYLSTAB_MPI_BIN=$(TEST_MPI) sh tests/bench.sh $(BENCHES)

# The default regime map of both models, system (10) and the large-angle
# one (the answer to the paper's Section 4): each model's map (both sweeps),
# joined into results/map.csv with a first column `model` (small, large),
# drawn by plots/section4_map.gp as four strips with the paper's
# observations; about 2 s of wall time on 2 threads after the build.
MAP_ARGS ?= --nu 0.5:3.5:0.01 --sweep both --threads 2
map: $(DEPS_FIRST) $(BIN)
	@mkdir -p results
	$(BIN) map $(MAP_ARGS) --quiet --set model=small --out results/map_small.csv.part
	$(BIN) map $(MAP_ARGS) --quiet --set model=large --out results/map_large.csv.part
	sh mk/join_maps.sh small results/map_small.csv.part \
	  large results/map_large.csv.part > results/map.csv.part
	mv results/map.csv.part results/map.csv
	rm -f results/map_small.csv.part results/map_large.csv.part
	gnuplot -e "datafile='results/map.csv'; outfile='results/mode_map.png'" plots/section4_map.gp
	@echo "cylstab: wrote results/map.csv and results/mode_map.png"

# The default regime chart: nu 1.0-3.5 step 0.01 x Jy 0.03-0.10 step 0.001,
# both sweeps (251 x 71 speeds x 2 = 35 642 runs); interrupted, `make chart`
# again continues it from results/chart.csv.journal (--resume).
CHART_ARGS ?= --nu 1.0:3.5:0.01 --par Jy=0.03:0.10:0.001 --sweep both \
              --threads 2
chart: $(DEPS_FIRST) $(BIN)
	@mkdir -p results
	$(BIN) map $(CHART_ARGS) --resume --out results/chart.csv
	gnuplot -e "datafile='results/chart.csv'; outfile='results/regime_chart.png'" \
	  plots/regime_chart.gp
	@echo "cylstab: wrote results/chart.csv and results/regime_chart.png"

# The suite in its own folder with the sanitizers on (the CLI tests run the
# sanitized tool: BIN).
ASAN_SAN := -fsanitize=address,undefined -fno-omit-frame-pointer
asan:
	$(MAKE) BUILD=build-asan BIN=build-asan/cylstab \
	  MPI_BIN=build-asan/cylstab-mpi CFLAGS="-O1 -g" \
	  SANITIZE="$(ASAN_SAN)" test

# ---- fuzzing: clang's libFuzzer with ASan and UBSan (build-fuzz/) ----
# One harness per reader of outside input: tests/fuzz/fuzz_NAME.c and its
# seed corpus tests/fuzz/corpus/NAME/ (committed): the parameter file, the
# classify CSV, options and ranges, the gyroscope record, the fit's target
# file, the map grid's journal (read back by --resume). A reader added later (a
# fit's target file, a new record format) gets a harness by adding its
# NAME here and those two files; a harness may use the CLI objects in
# FUZZ_CLI (the tool's own code for options, ranges and the CSV series).
# `make fuzz` runs each FUZZ_S seconds; a crash fails the target and its
# input is left in build-fuzz/crash-NAME-*: add it to the corpus (a test:
# `make fuzz-regress` runs the corpus once), then fix it.
FUZZ_TARGETS := params_ini series_csv cli_args record fit_target journal
FUZZ_S    ?= 60
FUZZ_CC   ?= clang
FUZZ_DIR  := build-fuzz
FUZZ_SAN  := -fsanitize=address,undefined -fno-sanitize-recover=undefined \
             -fno-omit-frame-pointer
FUZZ_CLI  := $(patsubst %,$(BUILD)/src/cli/%.o,cli cli_args cli_options series_csv)
FUZZ_BINS := $(FUZZ_TARGETS:%=$(BUILD)/fuzz_%)

fuzz-build: | $(DEPS_FIRST)
	@sh mk/deps.sh fuzz
	$(MAKE) --no-print-directory BUILD=$(FUZZ_DIR) CC=$(FUZZ_CC) CFLAGS="-O1 -g" \
	  SANITIZE="$(FUZZ_SAN) -fsanitize=fuzzer-no-link" \
	  $(FUZZ_TARGETS:%=$(FUZZ_DIR)/fuzz_%)

$(BUILD)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_common.h $(LIB) $(FUZZ_CLI)
	$(CC) $(ALL_CPPFLAGS) -Isrc/cli $(ALL_CFLAGS) -fsanitize=fuzzer $< \
	  $(FUZZ_CLI) $(LIB) $(LDLIBS) $(ALL_LDFLAGS) -fsanitize=fuzzer -o $@

fuzz: fuzz-build
	@sh tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_S) $(FUZZ_TARGETS)

fuzz-regress: fuzz-build
	@sh tests/fuzz/run.sh $(FUZZ_DIR) 0 $(FUZZ_TARGETS)

# ---- the command line fuzzed: tests/fuzz/cli_fuzz.py mutates a valid quick
# command of every verb (tokens replaced by hostile values or files of a
# small corpus of valid and broken inputs, dropped, swapped, repeated;
# options inserted from the verb's --help) with a seeded generator
# (FUZZ_CLI_SEED), runs each case on the tool and on its ASan/UBSan build
# (build-asan/, as make asan builds it), and fails on a signal, an exit code
# outside {0, 1, 2}, an output or a temporary left after a failure, a
# sanitizer report, or a run over FUZZ_CLI_T seconds (4 times that under
# the sanitizers). The findings, with the command that reproduces each, in
# $(BUILD)/fuzz-cli/findings.txt.
FUZZ_CLI_S    ?= 60
FUZZ_CLI_SEED ?= 1
FUZZ_CLI_T    ?= 30
fuzz-cli: $(BIN) | $(DEPS_FIRST)
	$(MAKE) --no-print-directory BUILD=build-asan BIN=build-asan/cylstab \
	  CFLAGS="-O1 -g" SANITIZE="$(ASAN_SAN)" build-asan/cylstab
	$(PYTHON) tests/fuzz/cli_fuzz.py --seconds $(FUZZ_CLI_S) \
	  --seed $(FUZZ_CLI_SEED) --time-bound $(FUZZ_CLI_T) \
	  --work $(BUILD)/fuzz-cli $(abspath $(BIN)) $(abspath build-asan/cylstab)

# ---- ThreadSanitizer: the verbs that take --threads (the commands are in
# tests/tsan.sh), the tool built by clang -fsanitize=thread in build-tsan/
tsan: | $(DEPS_FIRST)
	@sh mk/deps.sh tsan
	$(MAKE) --no-print-directory BUILD=build-tsan BIN=build-tsan/cylstab \
	  CC=clang CFLAGS="-O1 -g" SANITIZE="-fsanitize=thread" build-tsan/cylstab
	sh tests/tsan.sh build-tsan/cylstab

# ---- valgrind's memcheck: the CLI tests (tests/test_cli*.c) with the tool
# run under it; any memcheck error fails (tests/valgrind.sh)
valgrind: $(BIN) $(TESTS)
	@sh mk/deps.sh valgrind
	sh tests/valgrind.sh $(BUILD) $(BIN)

format:
	clang-format -i $(CORE_SRC) $(CYL_SRC) $(CLI_SRC) $(MPI_SRC) $(CORE_TEST_SRC) $(TEST_SRC) \
	  $(BENCH_SRC) include/cylstab.h include/cylstab/*.h include/cylstab/*/*.h \
	  src/*/*.h tests/*.h tests/core/*.h examples/*.c 2>/dev/null || true

clean:
	rm -rf build build-asan build-fuzz build-tsan bin

-include $(CORE_OBJ:.o=.d) $(CYL_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(CORE_PIC:.o=.d) \
  $(CYL_PIC:.o=.d) $(CORE_TESTS:=.d) $(TESTS:=.d) $(SLOW_TESTS:=.d) $(BENCHES:=.d) \
  $(MPI_OBJ:.o=.d) $(CLI_PIC:.o=.d)
