# Treetops — plain Makefile, out-of-source build in build/.
# make run | test | bench | soak | fuzz | check-asan | install | manual | clean

PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
CXX     ?= g++
OPT     ?= -O2
SAN     ?=
FUZZ_SECONDS ?= 600
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)

PKGS      := gsl fmt ncursesw formw menuw
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
# Release builds drop assertions (Eigen's bounds checks cost in the right-hand
# side); sanitizer builds (check-asan) keep them.
NDEBUG    ?= $(if $(SAN),,-DNDEBUG)
CXXFLAGS  ?= $(OPT) -g
CXXFLAGS  += $(NDEBUG)
CXXFLAGS  += -std=c++20 -Wall -Wextra -MMD -MP $(SAN) -Ilib -Isetup -isystem /usr/include/eigen3 $(PKG_CFLAGS)
LDFLAGS   += $(SAN) -rdynamic
LDLIBS    += $(PKG_LIBS) -ldl

LIB_SRC     := $(shell find lib -name '*.cpp' | sort)
CORE_SRC    := $(shell find setup/core -name '*.cpp' 2>/dev/null | sort)
TREETOPS_SRC := $(wildcard sim/treetops/*.cpp)
TREEPLOT_SRC := $(wildcard sim/treeplot/*.cpp)
TREESET_SRC := $(wildcard setup/treeset/*.cpp)
TREEFLX_SRC := $(wildcard setup/treeflx/*.cpp)
TEST_SRC    := $(wildcard tests/unit/*.cpp)
BENCH_SRC   := $(filter-out bench/peers_%.cpp,$(wildcard bench/*.cpp))
PEERS_SRC   := $(wildcard bench/peers_*.cpp)
USERLIB_SRC := $(wildcard data/userctl/*.c)

obj = $(patsubst %.cpp,$(BUILD)/obj/%.o,$(1))
LIB_OBJ   := $(call obj,$(LIB_SRC))
CORE_OBJ  := $(call obj,$(CORE_SRC))
LIBA      := $(BUILD)/libtreetops.a
COREA     := $(BUILD)/libtreeset.a
PROGRAMS  := $(BUILD)/treetops $(BUILD)/treeplot $(BUILD)/treeset $(BUILD)/treeflx
USERLIBS  := $(patsubst data/userctl/%.c,data/userctl/%.so,$(USERLIB_SRC))

.PHONY: all deps run test test-engines unit bench bench-campaign bench-peers soak fuzz check-asan install manual clean
all: $(PROGRAMS) $(BUILD)/unit_tests $(USERLIBS)

deps:
	@bash .ci/deps.sh

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -c $< -o $@

$(LIBA): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(COREA): $(CORE_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/treetops: $(call obj,$(TREETOPS_SRC)) $(LIBA)
	$(CXX) $(LDFLAGS) -o $@ $^ $(LDLIBS)
$(BUILD)/treeplot: $(call obj,$(TREEPLOT_SRC)) $(LIBA)
	$(CXX) $(LDFLAGS) -o $@ $^ $(LDLIBS)
$(BUILD)/treeset: $(call obj,$(TREESET_SRC)) $(COREA) $(LIBA)
	$(CXX) $(LDFLAGS) -o $@ $^ $(LDLIBS)
$(BUILD)/treeflx: $(call obj,$(TREEFLX_SRC)) $(LIBA)
	$(CXX) $(LDFLAGS) -o $@ $^ $(LDLIBS)
$(BUILD)/unit_tests: $(call obj,$(TEST_SRC)) $(COREA) $(LIBA) | $(USERLIBS)
	$(CXX) $(LDFLAGS) -o $@ $^ $(LDLIBS)
$(BUILD)/bench: $(call obj,$(BENCH_SRC)) $(LIBA)
	$(CXX) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# Example user controllers (shared libraries loaded through USERLIB cards).
data/userctl/%.so: data/userctl/%.c lib/ctrl/treetops_user.h
	$(CC) -O2 -Wall -Wextra -fPIC -shared -Ilib/ctrl -o $@ $<

run: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all
	@bash tests/show_run.sh

test: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all
	@bash tests/run.sh

# campaign executors against real engines: sshd and a one-node Slurm cluster (manual/campaigns.md)
test-engines: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all
	@bash tests/engines/run.sh

bench: deps
	@$(MAKE) --no-print-directory $(BUILD)/bench
	@$(BUILD)/bench

bench-campaign: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all
	@bash bench/campaign.sh

# Simbody 3.7 and MuJoCo 2.2.2 (Debian packages) are installed here, for this
# target only: they are benchmark dependencies, not the programs'.
PEER_PKGS := libsimbody-dev libmujoco-dev
# Simbody 3.7's headers are ambiguous under C++20 (reversed ==): its file is C++17
PEER_CFLAGS = $(filter-out -std=%,$(shell pkg-config --cflags simbody 2>/dev/null))
PEER_LIBS = $(shell pkg-config --libs simbody 2>/dev/null) -lmujoco
bench-peers: deps
	@dpkg -s $(PEER_PKGS) >/dev/null 2>&1 || { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $(PEER_PKGS); }
	@$(MAKE) --no-print-directory $(BUILD)/bench-peers
	@$(BUILD)/bench-peers

$(BUILD)/obj/bench/peers_simbody.o: bench/peers_simbody.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -isystem /usr/include/simbody $(PEER_CFLAGS) -std=c++17 -UNDEBUG -c $< -o $@

$(BUILD)/bench-peers: $(call obj,$(PEERS_SRC)) $(LIBA)
	$(CXX) $(LDFLAGS) $^ -o $@ $(LDLIBS) $(PEER_LIBS)

soak: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all
	@bash tests/soak.sh

check-asan: deps
	@$(MAKE) --no-print-directory -j$(JOBS) BUILD=build-asan OPT=-O1 SAN="-fsanitize=address,undefined -fno-omit-frame-pointer" all
	@BUILD=build-asan ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 bash tests/run.sh

fuzz: deps
	@bash tests/fuzz/run.sh $(FUZZ_SECONDS)

manual: deps
	@bash manual/build.sh

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include/treetops $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(PROGRAMS) $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(LIBA) $(DESTDIR)$(PREFIX)/lib
	install -m 644 lib/ctrl/treetops_user.h $(DESTDIR)$(PREFIX)/include/treetops
	install -m 644 manual/man/*.1 $(DESTDIR)$(PREFIX)/share/man/man1

clean:
	rm -rf build build-asan build-fuzz data/userctl/*.so

-include $(shell find $(BUILD) build-asan -name '*.d' 2>/dev/null)
