# Fuzzing of every reader of untrusted input (tests/fuzz; not part of `test` or the default job).
#   make -C pipelines fuzz                configure and build the fuzz build, run each target
#   make -C pipelines fuzz FUZZ_RUNS=200000 FUZZ_TARGETS="case msh"   longer, or only some targets
# The fuzz build lives in its own folder: clang with libFuzzer, every gisim library compiled
# with ASan/UBSan (-O1, so the sanitizers see the code as written). Each target runs a fixed
# number of executions (20,000; 2,000 for the .msh reader, which starts Gmsh per input;
# FUZZ_RUNS replaces both) from its seeds in tests/fuzz/corpus/<target>. The table
# gives executions, exec/s, coverage (cov: edges, ft: features from libFuzzer's last status
# line) and findings, whose inputs land in $(RESULTS)/fuzz/artifacts/<target>/. The target
# fails if any target finds something.

FUZZ_BUILD   ?= $(REPO)/build-fuzz
FUZZ_CXX     ?= clang++-14
FUZZ_CC      ?= clang-14
FUZZ_RUNS    ?=
FUZZ_TARGETS ?=
FUZZ_OUT     := $(RESULTS)/fuzz

$(FUZZ_BUILD)/CMakeCache.txt:
	cmake -S $(REPO) -B $(FUZZ_BUILD) -DGISIM_BUILD_FUZZERS=ON -DGISIM_BUILD_TESTS=OFF \
	  -DCMAKE_CXX_COMPILER=$(FUZZ_CXX) -DCMAKE_C_COMPILER=$(FUZZ_CC) \
	  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_C_FLAGS_DEBUG="-O1 -g"

.PHONY: fuzz
fuzz: $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target gisim_fuzzers
	FUZZ_RUNS=$(FUZZ_RUNS) bash $(REPO)/tests/fuzz/run_fuzzers.sh $(FUZZ_BUILD)/tests/fuzz $(FUZZ_OUT) $(FUZZ_TARGETS)
