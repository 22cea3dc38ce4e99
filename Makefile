# flexloads - top-level build.
#
#   make            build libcommon and every program into bin/
#   make test       build, then run the cmocka unit tests, the shell tests and the case regressions, then
#                   build them with AddressSanitizer and UBSan and run them again (what CI runs)
#   make check      the first pass of make test only (release build; quicker while developing)
#   make asan       the second pass only: the tests with AddressSanitizer and UBSan (objects in build/asan)
#   make valgrind   the unit tests under valgrind memcheck, and the shell tests with every program wrapped in it
#   make bench      build and run the benchmarks in bench/ (they print their figures)
#   make fuzz       build the libFuzzer targets with clang-14 and run each FUZZ_SECONDS (default 60)
#   make clean
#
# Layout: libcommon/*.c -> libflcommon.a. A program directory P holds main.c (options, main, run) and any
# other modules; the other modules form libP.a so unit tests (tests/unit/test_P_*.c) can reach them.
# Unit tests named test_<prog>_*.c link with lib<prog>.a; the others with libcommon only.

PROGRAMS := modes interp dublat flexstab eom loads eqmod qr rha ths flmat flplot
VERSION  := 0.1.0

CC       ?= gcc
ifeq ($(CC),cc)
CC       := gcc
endif
SAN      ?= 0
ifeq ($(SAN),1)
OUT      := build/asan
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
OPT      := -O1
else
OUT      := build/release
SANFLAGS :=
OPT      := -O2
endif
BIN      := $(if $(filter 1,$(SAN)),$(OUT)/bin,bin)
NPROC    := $(shell nproc 2>/dev/null || echo 2)

CPPFLAGS := -Ilibcommon -I/usr/include/suitesparse -DFL_VERSION='"$(VERSION)"' -D_DEFAULT_SOURCE
CFLAGS   := -std=c17 $(OPT) -g -Wall -Wextra -Werror -fopenmp $(SANFLAGS)
LDFLAGS  := -fopenmp $(SANFLAGS)
LDLIBS   := -lcholmod -lklu -lamd -lcolamd -lsuitesparseconfig -larpack \
            -lsundials_cvode -lsundials_ida -lsundials_sunlinsolklu -lsundials_nvecserial \
            -lsundials_sunmatrixsparse -lsundials_sunlinsoldense -lsundials_sunmatrixdense \
            -llapacke -llapack -lopenblas -lfftw3 -lm

LIB_SRC  := $(sort $(wildcard libcommon/*.c))
LIB_OBJ  := $(LIB_SRC:%.c=$(OUT)/%.o)
LIBCOMMON := $(OUT)/libflcommon.a

UNIT_SRC := $(sort $(wildcard tests/unit/test_*.c))
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(OUT)/tests/%)

.PHONY: all test check asan valgrind bench clean demo fuzz
all: $(PROGRAMS:%=$(BIN)/%) $(UNIT_BIN)

$(OUT)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@

# dublat's SIMD kernel and horseshoe: lets gcc vectorise sqrt and selects; changes no value. vmath.o:
# libmvec's vector sin, cos, exp (dublat/vmath.c).
$(OUT)/dublat/horseshoe.o $(OUT)/dublat/kernel.o $(OUT)/dublat/vmath.o: CFLAGS += -fno-math-errno -fno-trapping-math

$(LIBCOMMON): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

# Per-program library of the non-main modules, and the program itself.
define PROGRAM_RULES
$(1)_SRC := $$(sort $$(filter-out $(1)/main.c,$$(wildcard $(1)/*.c)))
$(1)_OBJ := $$($(1)_SRC:%.c=$(OUT)/%.o)
$(OUT)/lib$(1).a: $$($(1)_OBJ)
	@mkdir -p $$(dir $$@)
	@rm -f $$@
	ar rcs $$@ $$^ $(OUT)/empty.o
$(BIN)/$(1): $(OUT)/$(1)/main.o $(OUT)/lib$(1).a $(LIBCOMMON)
	@mkdir -p $$(dir $$@)
	$$(CC) $$(LDFLAGS) -o $$@ $$^ $$(LDLIBS)
endef
$(foreach p,$(PROGRAMS),$(eval $(call PROGRAM_RULES,$(p))))

$(OUT)/empty.o:
	@mkdir -p $(dir $@)
	echo 'typedef int fl_empty_translation_unit;' | $(CC) $(CFLAGS) -x c -c - -o $@
$(foreach p,$(PROGRAMS),$(OUT)/lib$(p).a): $(OUT)/empty.o

# flexstab reuses dublat's slender-body code (dublat/bodies.c, kernel.c) for CAERO2 bodies at k = 0
# (docs/flexstab.md "Bodies"): libdublat.a before libflcommon.a on its link line and on its unit tests'.
$(BIN)/flexstab: $(OUT)/libdublat.a
$(BIN)/flexstab: LDLIBS := $(OUT)/libdublat.a $(LIBCOMMON) $(LDLIBS)
$(filter $(OUT)/tests/test_flexstab_%,$(UNIT_BIN)): $(OUT)/libdublat.a
$(OUT)/tests/test_flexstab_%: LDLIBS := $(OUT)/libdublat.a $(LIBCOMMON) $(LDLIBS)

# Unit tests: test_<prog>_*.c links with lib<prog>.a when <prog> is a program.
unit_prog = $(firstword $(filter $(PROGRAMS),$(word 2,$(subst _, ,$(notdir $(1))))))
# Keep intermediate objects (test objects are built through a pattern chain), so nothing is deleted after
# the test summary line and rebuilds stay incremental.
.SECONDARY:
.SECONDEXPANSION:
$(OUT)/tests/%: $(OUT)/tests/unit/%.o $$(if $$(call unit_prog,$$*),$(OUT)/lib$$(call unit_prog,$$*).a) $(LIBCOMMON)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ -lcmocka $(LDLIBS)

# make test: the release pass, then the sanitizer pass (issue 17: CI runs the sanitizer build); one count.
test: all
	@$(MAKE) --no-print-directory $(if $(filter -j%,$(MAKEFLAGS)),,-j$(NPROC)) SAN=1 all
	@FL_BIN=$(abspath $(BIN)) FL_UNIT=$(abspath $(OUT)/tests) FL_SAN_BIN=$(abspath build/asan/bin) \
	    FL_SAN_UNIT=$(abspath build/asan/tests) sh tests/run-tests.sh

check: all
	@FL_BIN=$(abspath $(BIN)) FL_UNIT=$(abspath $(OUT)/tests) sh tests/run-tests.sh

asan:
	$(MAKE) SAN=1 check

valgrind: all
	@FL_BIN=$(abspath $(BIN)) FL_UNIT=$(abspath $(OUT)/tests) FL_VALGRIND=1 sh tests/run-tests.sh

bench: all
	@FL_BIN=$(abspath $(BIN)) sh bench/run-bench.sh

FUZZ_SECONDS ?= 60
fuzz:
	FUZZ_JOBS=2 sh tests/fuzz/run-fuzz.sh $(FUZZ_SECONDS)

demo: all
	@FL_BIN=$(abspath $(BIN)) sh cases/demo.sh

clean:
	rm -rf build bin

-include $(shell find build -name '*.d' 2>/dev/null)
