# qcar: modal and frequency-domain analysis of the two-mass quarter-car.
# Plain GNU make. `make help` lists the targets.

VERSION     := 0.1.0
SOVERSION   := 0
PREFIX      ?= /usr/local
DESTDIR     ?=
BUILD       ?= build
# The other builds live beside $(BUILD) and are named after it.
SAN_DIR     := $(BUILD)-san
SANC_DIR    := $(BUILD)-san-clang
O0_DIR      := $(BUILD)-O0
FUZZ_DIR    := $(BUILD)-fuzz

CC          ?= cc
NM          ?= nm
OPT         ?= -O2 -g
WARN        := -std=c11 -Wall -Wextra -Wshadow -Wconversion -Wmissing-prototypes \
               -Wstrict-prototypes -Wpedantic
CPPFLAGS    += -Iinclude -D_POSIX_C_SOURCE=200809L -DQCAR_VERSION='"$(VERSION)"'
# No fused multiply-add the source does not write: gcc contracts a*b+c by
# default wherever the target has FMA (arm64, x86-64 with -march=native),
# and the last digits would then depend on the machine (doc/testing.md).
FPFLAGS     := -ffp-contract=off
CFLAGS      += $(OPT) $(WARN) $(FPFLAGS) -fPIC -fvisibility=hidden $(SAN)
LDFLAGS     += $(SAN)
DEPLIBS     := -llapacke -llapack -lblas -lfftw3 -linih -lm
# The program (and the tests and benchmarks, so that they run what it runs)
# carries its numerical libraries inside: LAPACKE, reference LAPACK and BLAS
# (with the Fortran run-time they need), FFTW and inih linked statically,
# only libc and libm from the system.  A 4 x 4
# eigenproblem gains nothing from an optimised BLAS, and loading one (any
# system where OpenBLAS is the BLAS alternative: 36 MB, 17,000 relocations,
# a thread started before main) costs more than the whole paper study
# (doc/performance.md).  Debian's liblapack.a and libblas.a are themselves
# alternatives, so the reference archives are named by path where they
# exist.  The shared library keeps DEPLIBS: it honours the system's choice.
MULTIARCH   := $(shell $(CC) -print-multiarch 2>/dev/null)
REF_LAPACK  := $(firstword $(wildcard /usr/lib/$(MULTIARCH)/lapack/liblapack.a) -llapack)
REF_BLAS    := $(firstword $(wildcard /usr/lib/$(MULTIARCH)/blas/libblas.a) -lblas)
PROGLIBS    := -static-libgcc -Wl,-Bstatic -llapacke $(REF_LAPACK) $(REF_BLAS) -lgfortran \
               -lquadmath -lfftw3 -linih -Wl,-Bdynamic -lm
# It is linked statically as a whole, libc and libm included: with no
# shared object to load, map and relocate it starts in less time than the
# dynamically linked /bin/true (doc/performance.md, "Start-up").  qcar
# uses nothing of libc that needs dlopen (no NSS, iconv or locales).  The
# sanitizers need the dynamic libc, so a build with SAN links libc and libm
# dynamically, as does PROG_STATIC= .
comma       := ,
ifeq ($(strip $(SAN)),)
PROG_STATIC ?= -static
endif
# A static libgfortran calls the POSIX thread functions through weak
# references, once the program has threads at all (pthread_key_create is
# linked); any of them that nothing else pulls into a static link stays
# address 0, and the Fortran run-time called it while closing its units
# at exit (tests/static_threads.c).  So the static link takes them all.
GTHREAD_SYMS := pthread_cond_broadcast pthread_cond_destroy pthread_cond_init pthread_cond_wait \
                pthread_create pthread_getspecific pthread_join pthread_key_create \
                pthread_key_delete pthread_mutex_destroy pthread_mutex_init pthread_mutex_lock \
                pthread_mutex_trylock pthread_mutex_unlock pthread_once pthread_self \
                pthread_setspecific __pthread_key_create
PROGLINK    := $(if $(strip $(PROG_STATIC)),$(PROG_STATIC) $(filter-out -Wl$(comma)-B%,$(PROGLIBS)) \
                 $(addprefix -Wl$(comma)-u$(comma),$(GTHREAD_SYMS)),$(PROGLIBS))
# The batch stage of the library (src/batch/run.c) starts the worker
# threads of a sweep; the library and everything linking it take -pthread.
THREADS     := -pthread
# The link of the program, and of what must be linked as it is (its libc
# build, the benchmarks, tests/static_threads): one definition, so that
# none of them drifts from it.
PROG_LD      = $(CC) $(LDFLAGS) $(THREADS)
TESTLIBS    := -lcriterion

# One folder per stage of the pipeline under src/ (doc/architecture.md);
# src/cli/ is the program, everything else the library.
MODULES     := core model io modes freq time spectrum road sweep batch study
# The pipeline the layer check enforces: the modules in order, then the program.
LAYERS      := $(MODULES) cli
LIB_SRC     := $(foreach m,$(MODULES),$(wildcard src/$(m)/*.c))
CLI_SRC     := $(wildcard src/cli/*.c)
TEST_SRC    := $(wildcard tests/test_*.c)
BENCH_SRC   := $(wildcard tests/bench/bench_*.c)
LIB_OBJ     := $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
CLI_OBJ     := $(CLI_SRC:src/%.c=$(BUILD)/obj/%.o)
TEST_BIN    := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH_BIN   := $(BENCH_SRC:tests/bench/%.c=$(BUILD)/bench/%)

STATIC      := $(BUILD)/libqcar.a
SHARED      := $(BUILD)/libqcar.so.$(VERSION)
QCAR        := $(BUILD)/qcar

.PHONY: all run test bench bench-peers fftw-measured examples install uninstall deps clean help check-tests \
        check-layers test-layers test-san test-valgrind test-O0 test-slurm fuzz fuzz-build
.DELETE_ON_ERROR:

all: $(STATIC) $(SHARED) $(BUILD)/libqcar.so $(QCAR)

help:
	@echo 'make          build $(STATIC), $(BUILD)/libqcar.so and $(QCAR)'
	@echo 'make run      set up dependencies, build, run the paper study into plots/out'
	@echo 'make test     set up dependencies, build, run the whole test suite'
	@echo 'make bench    build and run the benchmarks (figures, no pass/fail)'
	@echo 'make bench-peers   the paper, road and sweep studies in SciPy/NumPy and Octave, timed beside qcar'
	@echo 'make fftw-measured remake src/core/fftw_measured.h, the FFTW_PATIENT wisdom of the default road (by hand)'
	@echo 'make install  PREFIX=$(PREFIX) DESTDIR=... install binary, libraries, headers, qcar.pc, man page, plot scripts'
	@echo 'make check-layers   no file cycle, no edge up the pipeline $(LAYERS) (nm)'
	@echo 'make test-san       the suite under ASan+UBSan: gcc into $(SAN_DIR)/, clang into $(SANC_DIR)/'
	@echo 'make test-valgrind  the main commands under valgrind (memcheck)'
	@echo 'make test-O0        -O0 and -O2 builds agree digit for digit ($(O0_DIR)/)'
	@echo 'make test-slurm     a sweep as a Slurm job array on a one-node cluster of its own (root)'
	@echo 'make fuzz FUZZ_SECONDS=N  each libFuzzer harness N s (default 60), clang, ASan+UBSan'

# Header dependencies come from the compiler (-MMD), one .d per object.
# The library's files see their private headers through -Isrc; the
# program (src/cli/) sees the public ones only.
$(BUILD)/obj/cli/%.o: src/cli/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(THREADS) -MMD -MP -c $< -o $@

$(BUILD)/obj/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Isrc $(CFLAGS) $(THREADS) -MMD -MP -c $< -o $@

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d)

$(BUILD)/obj/cli $(BUILD)/tests $(BUILD)/bench $(BUILD)/examples:
	mkdir -p $@

$(STATIC): $(LIB_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

$(SHARED): $(LIB_OBJ)
	$(CC) -shared -Wl,-soname,libqcar.so.$(SOVERSION) $(LDFLAGS) $(THREADS) -o $@ $^ $(DEPLIBS)

$(BUILD)/libqcar.so: $(SHARED)
	ln -sf libqcar.so.$(VERSION) $(BUILD)/libqcar.so.$(SOVERSION)
	ln -sf libqcar.so.$(VERSION) $@

$(QCAR): $(CLI_OBJ) $(STATIC)
	$(PROG_LD) -o $@ $(CLI_OBJ) $(STATIC) $(PROGLINK)

# The same program linked against the shared LAPACKE and FFTW, for the tests
# that preload the failure-injection shim in front of them (a call inside
# the executable cannot be interposed).
$(BUILD)/tests/qcar-dynamic: $(CLI_OBJ) $(STATIC) | $(BUILD)/tests
	$(CC) $(LDFLAGS) $(THREADS) -o $@ $(CLI_OBJ) $(STATIC) $(DEPLIBS)

# The program with libc and libm linked dynamically, as PROG_STATIC=
# builds it, for valgrind: memcheck can replace malloc only in a program
# that loads libc.
$(BUILD)/tests/qcar-libc: $(CLI_OBJ) $(STATIC) | $(BUILD)/tests
	$(PROG_LD) -o $@ $(CLI_OBJ) $(STATIC) $(PROGLIBS)

# A program linked as qcar is, with one thread and LAPACK: it must exit
# cleanly (the weak thread references of a static libgfortran, above).
$(BUILD)/tests/static_threads: tests/static_threads.c $(STATIC) | $(BUILD)/tests
	$(PROG_LD) $(CPPFLAGS) $(CFLAGS) -o $@ $< $(STATIC) $(PROGLINK)

# FFTW wisdom for the default record's plan, made on this machine by the
# FFTW the program links (tools/fftw_wisdom.c, doc/performance.md): the
# plan FFTW_ESTIMATE finds, without the search.  If the tool cannot run
# (cross-compiling), the wisdom is empty and FFTW plans as it would anyway.
$(BUILD)/gen/fftw_wisdom: tools/fftw_wisdom.c src/core/fftw.c src/core/core_private.h
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Isrc -std=c11 -O2 -o $@ tools/fftw_wisdom.c -Wl,-Bstatic -lfftw3 \
	  -Wl,-Bdynamic -lm
$(BUILD)/gen/fftw_wisdom.h: $(BUILD)/gen/fftw_wisdom
	$< > $@.tmp || printf 'static const char core_fftw_wisdom[] = "";\n' > $@.tmp
	mv $@.tmp $@
$(BUILD)/obj/core/fftw.o: $(BUILD)/gen/fftw_wisdom.h

# The measured wisdom of the default road's transforms (FFTW_PATIENT,
# seconds of timing): made by hand, kept in the source, so that every
# build makes the same plan.  Run after a change of FFTW or of the road's
# default transforms (the Welch segment, the synthesis length: the test
# road_simulate/default_transforms_are_the_measured_ones names them).
fftw-measured: $(BUILD)/gen/fftw_wisdom
	$< --measured 16384 600250 > src/core/fftw_measured.h.tmp
	mv src/core/fftw_measured.h.tmp src/core/fftw_measured.h
$(BUILD)/obj/core/fftw.o: CPPFLAGS += -I$(BUILD)/gen

# The powers of ten of the shortest number format (src/core/format.c),
# computed at build time in exact integer arithmetic by tools/format_pow10.c,
# which also checks the formatter's exponent estimates and fails if one is off.
$(BUILD)/gen/format_pow10: tools/format_pow10.c src/core/core_private.h
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Isrc -std=c11 -O2 -o $@ tools/format_pow10.c
$(BUILD)/gen/format_pow10.h: $(BUILD)/gen/format_pow10
	$< > $@.tmp
	mv $@.tmp $@
$(BUILD)/obj/core/format.o: $(BUILD)/gen/format_pow10.h
$(BUILD)/obj/core/format.o: CPPFLAGS += -I$(BUILD)/gen

# The built-in models are the files of examples/models/, compiled into the
# library as they are (tools/embed_text.c); a test checks the copy against
# the files.  Their order is the order qcar lists them in.
BUILTIN_MODELS := quarter quarter-seat half full
$(BUILD)/gen/embed_text: tools/embed_text.c
	@mkdir -p $(@D)
	$(CC) -std=c11 -O2 -o $@ tools/embed_text.c
$(BUILD)/gen/builtin_models.h: $(BUILD)/gen/embed_text $(BUILTIN_MODELS:%=examples/models/%.ini)
	$< $(foreach m,$(BUILTIN_MODELS),$(m) examples/models/$(m).ini) > $@.tmp
	mv $@.tmp $@
$(BUILD)/obj/io/model_file.o: $(BUILD)/gen/builtin_models.h
$(BUILD)/obj/io/model_file.o: CPPFLAGS += -I$(BUILD)/gen

# Tests may include src/ headers to reach internal routines; they link the
# static library so those symbols resolve.  Their header dependencies come
# from -MMD too, into TEST.d.
$(BUILD)/tests/%: tests/%.c $(STATIC) | $(BUILD)/tests
	$(CC) $(CPPFLAGS) -Isrc -DQCAR_BUILD_DIR='"$(BUILD)"' $(CFLAGS) -MMD -MP -MF $@.d -MT $@ \
	  $(LDFLAGS) $(THREADS) -o $@ $< $(STATIC) $(TESTLIBS) $(PROGLIBS) -lutil

# Benchmarks are linked as the program is (statically,
# with its heap set-up from src/cli/memory.c), so that a first call in
# one of them costs what it costs in qcar.
$(BUILD)/bench/%: tests/bench/%.c $(STATIC) $(BUILD)/obj/cli/memory.o | $(BUILD)/bench
	$(PROG_LD) $(CPPFLAGS) -Isrc $(CFLAGS) -MMD -MP -MF $@.d -MT $@ -o $@ $< \
	  $(BUILD)/obj/cli/memory.o $(STATIC) $(PROGLINK)

-include $(TEST_BIN:=.d) $(BENCH_BIN:=.d)

# The example is built against an installed copy, through pkg-config only,
# so that it exercises exactly what a user of the library gets.
STAGE := $(abspath $(BUILD))/stage
examples: all
	$(MAKE) --no-print-directory install DESTDIR=$(STAGE) PREFIX=/usr >/dev/null
	mkdir -p $(BUILD)/examples
	PKG_CONFIG_SYSROOT_DIR=$(STAGE) PKG_CONFIG_PATH=$(STAGE)/usr/lib/pkgconfig \
	  sh -c 'for e in natfreq ride_modes sweep ride_sweep; do $(CC) $(WARN) $(OPT) $(FPFLAGS) $(SAN) examples/$$e.c \
	    -o $(BUILD)/examples/$$e $$(pkg-config --cflags qcar) -Wl,-rpath,$(STAGE)/usr/lib \
	    $$(pkg-config --libs qcar) || exit 1; done'

deps:
	@CC='$(CC)' sh tests/deps.sh

run: deps
	@$(MAKE) --no-print-directory all
	$(QCAR) paper --outdir plots/out

test: deps
	@$(MAKE) --no-print-directory -j2 check-tests

check-tests: all examples $(TEST_BIN) $(BUILD)/tests/libfailshim.so $(BUILD)/tests/qcar-dynamic \
             $(BUILD)/tests/static_threads
	@failed=; \
	$(BUILD)/tests/static_threads || { echo "static_threads: exit status $$?"; failed="$$failed static_threads"; }; \
	sh tests/run.sh $(BUILD) $(TEST_BIN) || failed="$$failed unit"; \
	sh tests/golden/run.sh $(QCAR) || failed="$$failed golden"; \
	sh tests/test_install.sh '$(MAKE)' $(BUILD) '$(CC) $(SAN)' || failed="$$failed install"; \
	CC='$(CC)' sh tests/test_deps.sh || failed="$$failed deps"; \
	CC='$(CC)' sh tests/test_layers.sh || failed="$$failed layers"; \
	NM='$(NM)' sh tests/check_layers.sh '$(LAYERS)' $(LIB_OBJ) $(CLI_OBJ) || failed="$$failed check-layers"; \
	if [ -n "$$failed" ]; then echo "make test: FAILED:$$failed"; exit 1; fi; \
	echo "make test: every stage passed (static_threads unit golden install deps layers check-layers)"

# The pipeline read from the objects (tests/check_layers.sh): no two files
# use each other, no file uses a later module, the program uses public
# names only, no command uses another, one gateway per outside library.
check-layers: $(LIB_OBJ) $(CLI_OBJ)
	@NM='$(NM)' sh tests/check_layers.sh '$(LAYERS)' $(LIB_OBJ) $(CLI_OBJ)

# The layer check's own tests, on hand-made objects.
test-layers:
	@CC='$(CC)' sh tests/test_layers.sh

# Failure injection: preloaded by the tests to make LAPACKE, FFTW and
# allocation fail on demand (see tests/shim/failshim.c).
$(BUILD)/tests/libfailshim.so: tests/shim/failshim.c | $(BUILD)/tests
	$(CC) -std=c11 -D_GNU_SOURCE -O2 -g -Wall -Wextra -fPIC -shared -o $@ $< -ldl -lm

# The whole suite with AddressSanitizer and UndefinedBehaviorSanitizer,
# with gcc and, when installed, clang.
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
SANENV   := ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
            LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
            UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
test-san: deps
	$(SANENV) $(MAKE) --no-print-directory BUILD=$(SAN_DIR) CC=gcc SAN='$(SANFLAGS)' \
	  OPT='-O1 -g' all examples check-tests
	@if command -v clang >/dev/null 2>&1 && printf 'int main(void){return 0;}\n' | \
	    clang $(SANFLAGS) -x c - -o $(SAN_DIR)/clang-probe >/dev/null 2>&1; then \
	  $(SANENV) $(MAKE) --no-print-directory BUILD=$(SANC_DIR) CC=clang \
	    SAN='$(SANFLAGS)' OPT='-O1 -g' all examples check-tests; \
	else echo 'test-san: clang with its sanitizer runtime not installed, gcc run only'; fi

# valgrind (memcheck) on the program's main commands; any error fails.
VALGRIND := valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite
test-valgrind: all $(BUILD)/tests/qcar-libc
	@sh tests/valgrind.sh $(BUILD)/tests/qcar-libc '$(VALGRIND)'

# A sweep as a Slurm job array on a one-node cluster the test starts and
# stops itself (tests/test_slurm.sh, doc/cluster.md): as root; installs
# slurm-wlm and munge when missing.
test-slurm: all
	@sh tests/test_slurm.sh $(BUILD)

# Determinism across optimisation levels: an -O0 build prints the same
# digits as the -O2 build (tests/optlevels.sh).
test-O0: all
	@$(MAKE) --no-print-directory BUILD=$(O0_DIR) OPT='-O0 -g' $(O0_DIR)/qcar
	@sh tests/optlevels.sh $(QCAR) $(O0_DIR)/qcar

# libFuzzer harnesses (clang, ASan+UBSan), each run FUZZ_SECONDS on a
# working corpus in $(FUZZ_DIR)/ seeded from tests/fuzz/.  A harness links
# the program's objects but main.o, as an archive, so that it takes what it
# needs however the program is split into files.
FUZZ_SECONDS ?= 60
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_HARNESS := vehicle args profile merge range model
FUZZ_CLI_OBJ := $(filter-out $(FUZZ_DIR)/obj/cli/main.o,$(CLI_SRC:src/%.c=$(FUZZ_DIR)/obj/%.o))
fuzz-build:
	$(MAKE) --no-print-directory BUILD=$(FUZZ_DIR) CC=clang OPT='-O1 -g' \
	  SAN='$(FUZZ_SAN) -fsanitize=fuzzer-no-link' $(FUZZ_DIR)/libqcar.a $(FUZZ_CLI_OBJ)
	rm -f $(FUZZ_DIR)/libcli.a
	$(AR) rcs $(FUZZ_DIR)/libcli.a $(FUZZ_CLI_OBJ)
	for h in $(FUZZ_HARNESS); do \
	  clang $(CPPFLAGS) -Isrc -O1 -g $(WARN) $(FUZZ_SAN) -fsanitize=fuzzer \
	    -o $(FUZZ_DIR)/fuzz_$$h tests/fuzz/fuzz_$$h.c $(FUZZ_DIR)/libcli.a \
	    $(FUZZ_DIR)/libqcar.a $(DEPLIBS) || exit 1; \
	done
fuzz: fuzz-build
	for h in $(FUZZ_HARNESS); do \
	  mkdir -p $(FUZZ_DIR)/corpus-$$h; \
	  $(FUZZ_DIR)/fuzz_$$h -max_total_time=$(FUZZ_SECONDS) \
	    -max_len=4096 -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 \
	    -dict=tests/fuzz/$$h.dict -artifact_prefix=$(FUZZ_DIR)/$$h- \
	    $(FUZZ_DIR)/corpus-$$h tests/fuzz/corpus-$$h || exit 1; \
	done

# Figures, never pass/fail (doc/performance.md); bench_startup times the
# built program.  bench-peers: the same studies in SciPy, NumPy and Octave, when
# they are installed ("not measured" otherwise).
bench: all $(BENCH_BIN)
	@for b in $(BENCH_BIN); do echo "== $$b"; \
	  case $$b in */bench_startup) $$b $(QCAR) ;; *) $$b ;; esac || exit 1; done

bench-peers: all $(BUILD)/bench/bench_startup $(BUILD)/bench/bench_ride $(BUILD)/bench/bench_ride_sweep
	@sh tests/bench/peers/run.sh $(BUILD)/bench/bench_startup $(QCAR)

# qcar.pc is written by install itself, for the PREFIX of that install (a
# file made once would keep the first PREFIX).  Libs carries an rpath to
# libdir, so that a program linked as the README says finds libqcar.so
# wherever it was installed.
PC_LINES = 'prefix=$(PREFIX)' 'libdir=$${prefix}/lib' 'includedir=$${prefix}/include' '' \
  'Name: qcar' 'Description: modal and frequency-domain analysis of the quarter-car suspension' \
  'Version: $(VERSION)' 'Requires.private: lapacke fftw3 inih' \
  'Libs: -L$${libdir} -Wl,-rpath,$${libdir} -lqcar' \
  'Libs.private: -llapacke -llapack -lblas -lgfortran -lquadmath -lfftw3 -linih -lm -lpthread' \
  'Cflags: -I$${includedir}'

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	  $(DESTDIR)$(PREFIX)/include/qcar $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(DESTDIR)$(PREFIX)/share/qcar/plots
	install -m 755 $(QCAR) $(DESTDIR)$(PREFIX)/bin/qcar
	install -m 644 $(STATIC) $(DESTDIR)$(PREFIX)/lib/libqcar.a
	install -m 755 $(SHARED) $(DESTDIR)$(PREFIX)/lib/libqcar.so.$(VERSION)
	ln -sf libqcar.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libqcar.so.$(SOVERSION)
	ln -sf libqcar.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libqcar.so
	install -m 644 include/qcar.h $(DESTDIR)$(PREFIX)/include/qcar.h
	install -m 644 include/qcar/*.h $(DESTDIR)$(PREFIX)/include/qcar/
	printf '%s\n' $(PC_LINES) > $(DESTDIR)$(PREFIX)/lib/pkgconfig/qcar.pc
	chmod 644 $(DESTDIR)$(PREFIX)/lib/pkgconfig/qcar.pc
	install -m 644 doc/qcar.1 $(DESTDIR)$(PREFIX)/share/man/man1/qcar.1
	install -m 644 plots/*.gp $(DESTDIR)$(PREFIX)/share/qcar/plots/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/qcar $(DESTDIR)$(PREFIX)/lib/libqcar.* \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig/qcar.pc $(DESTDIR)$(PREFIX)/share/man/man1/qcar.1
	rm -rf $(DESTDIR)$(PREFIX)/include/qcar $(DESTDIR)$(PREFIX)/include/qcar.h $(DESTDIR)$(PREFIX)/share/qcar

clean:
	rm -rf $(BUILD) $(SAN_DIR) $(SANC_DIR) $(O0_DIR) $(FUZZ_DIR)
