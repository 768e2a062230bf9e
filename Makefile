# cylstab — build, test, benchmark and the default regime map.
#   make          the libraries build/libcylstab_core.a (generic numerics),
#                 build/libcylstab.a (core + the cylinder) and bin/cylstab
#   make deps     install the Debian packages that are missing (run by the
#                 other targets too)
#   make test     build and run the cmocka test suite
#   make map      the default regime map: results/map.csv, results/mode_map.png
#   make bench    benchmarks
#   make asan     the test suite under AddressSanitizer/UBSan

CC      ?= cc
OPT     ?= -O2
WARN    := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes \
           -Wmissing-prototypes
ifeq ($(CI),true)
WARN    += -Werror
endif
CFLAGS  ?=
CFLAGS  += -std=c11 -D_POSIX_C_SOURCE=200809L $(OPT) -g $(WARN) -fopenmp \
           -Iinclude -MMD -MP
LDLIBS_CORE := -lsundials_kinsol -lsundials_cvode -lsundials_sunlinsoldense \
           -lsundials_sunmatrixdense -lsundials_nvecserial -llapacke -lopenblas -lfftw3 -lm
LDLIBS  := $(LDLIBS_CORE) -linih -lcjson
LDFLAGS += -fopenmp

BUILD   ?= build
CORE_SRC:= $(wildcard src/core/*.c)
CYL_SRC := $(wildcard src/cylinder/*.c)
CLI_SRC := $(wildcard src/cli/*.c)
CORE_TEST_SRC := $(wildcard tests/core/test_*.c)
TEST_SRC:= $(wildcard tests/test_*.c)
BENCH_SRC:= $(wildcard tests/bench_*.c)
CORE_OBJ:= $(CORE_SRC:%.c=$(BUILD)/%.o)
CYL_OBJ := $(CYL_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/%.o)
CORE_TESTS := $(CORE_TEST_SRC:tests/core/%.c=$(BUILD)/tests/core/%)
TESTS   := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCHES := $(BENCH_SRC:tests/%.c=$(BUILD)/tests/%)
CORE_LIB:= $(BUILD)/libcylstab_core.a
LIB     := $(BUILD)/libcylstab.a
BIN     := bin/cylstab

.PHONY: all deps test map bench asan clean format
.SECONDARY:
all: $(BIN)

deps:
	@sh mk/deps.sh

# The headers (and tools) the build needs; when one is missing, every build
# target runs `make deps` first, so that on a fresh machine `make test` and
# `make map` need nothing typed before them.
NEEDED := /usr/include/cvode/cvode.h /usr/include/kinsol/kinsol.h \
          /usr/include/lapacke.h /usr/include/ini.h /usr/include/cmocka.h \
          /usr/include/cjson/cJSON.h /usr/include/fftw3.h /usr/bin/gnuplot
MISSING := $(filter-out $(wildcard $(NEEDED)),$(NEEDED))
ifneq ($(MISSING),)
DEPS_FIRST := deps
endif

$(BUILD)/%.o: %.c | $(DEPS_FIRST)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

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

$(BIN): $(CLI_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) $(CLI_OBJ) $(LIB) $(LDLIBS) -o $@

# The core's tests link against the core alone: the linker proves that the
# generic numerics need nothing of the cylinder.
$(BUILD)/tests/core/%: $(BUILD)/tests/core/%.o $(CORE_LIB)
	$(CC) $(LDFLAGS) $< $(CORE_LIB) $(LDLIBS_CORE) -lcmocka -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(LIB)
	$(CC) $(LDFLAGS) $< $(LIB) $(LDLIBS) -lcmocka -o $@

test: $(BIN) $(CORE_TESTS) $(TESTS)
	@sh tests/layers.sh
	@sh tests/run.sh $(BUILD)/tests $(CORE_TESTS) $(TESTS)

bench: $(BIN) $(BENCHES)
	@sh tests/bench.sh $(BENCHES)

MAP_ARGS ?= --nu 0.5:3.5:0.01 --sweep both --threads 2
map: $(DEPS_FIRST) $(BIN)
	@mkdir -p results
	$(BIN) map $(MAP_ARGS) --out results/map.csv
	gnuplot -e "datafile='results/map.csv'; outfile='results/mode_map.png'" plots/mode_map.gp
	@echo "cylstab: wrote results/map.csv and results/mode_map.png"

# LDFLAGS given on the command line replaces the makefile's, hence
# -fopenmp again; the CLI tests must run the sanitized tool (CYLSTAB_BIN).
asan:
	CYLSTAB_BIN=build-asan/cylstab $(MAKE) BUILD=build-asan \
	  OPT="-O1 -fsanitize=address,undefined -fno-omit-frame-pointer" \
	  LDFLAGS="-fsanitize=address,undefined -fopenmp" BIN=build-asan/cylstab test

format:
	clang-format -i $(CORE_SRC) $(CYL_SRC) $(CLI_SRC) $(CORE_TEST_SRC) $(TEST_SRC) \
	  $(BENCH_SRC) include/cylstab/*/*.h src/*/*.h tests/*.h 2>/dev/null || true

clean:
	rm -rf build build-asan bin

-include $(CORE_OBJ:.o=.d) $(CYL_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(CORE_TESTS:=.d) \
  $(TESTS:=.d) $(BENCHES:=.d)
