# Sanitizer and fuzzing builds (docs/usage/testing.md; tools/run_tests.sh runs both).
#
# KNEESIM_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer for every
# target of this project (libraries, programs, tests). Meant for clang 14 in a
# separate build folder (build-asan). UB is fatal (-fno-sanitize-recover), so a
# test that triggers it fails instead of printing a line nobody reads. Frame
# pointers kept for readable ASan stacks. The project's -UNDEBUG rule
# (CMakeLists.txt, ../shared/NOTES.md) is untouched: it is added for every
# build and the sanitizers do not change NDEBUG.
#
# KNEESIM_BUILD_FUZZERS: the libFuzzer targets in tests/fuzz (clang only;
# -fsanitize=fuzzer needs Debian's libclang-rt-14-dev). Implies KNEESIM_SANITIZE
# so the inputs the fuzzers make are checked by ASan and UBSan.
option(KNEESIM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(KNEESIM_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang; implies KNEESIM_SANITIZE)" OFF)

if(KNEESIM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KNEESIM_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian packages clang, libclang-rt-14-dev)")
  endif()
  set(KNEESIM_SANITIZE ON CACHE BOOL "Build with AddressSanitizer + UndefinedBehaviorSanitizer" FORCE)
endif()

if(KNEESIM_SANITIZE)
  # Not object-size: Simbody 3.7's Mat::row(i) (SimTKcommon/internal/Mat.h)
  # returns reinterpret_cast<const Row<N,E,CS>&>(d[i*RS]), a strided view whose
  # declared extent runs past the Mat for every row but the first, so every
  # SimTK::Mat33 row access (in Simbody's headers and at each caller) is
  # reported, and a non-recoverable report cannot be suppressed by file. The
  # check only compares a reference's declared size with its object; an actual
  # out-of-bounds read or write is still caught by AddressSanitizer.
  set(KNEESIM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize=object-size
                              -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${KNEESIM_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  # The allocation-counting tests count through ASan's allocation hooks
  # instead of replacing malloc (tests/support/AllocationCounter.cpp).
endif()

if(KNEESIM_BUILD_FUZZERS)
  # Coverage instrumentation (libFuzzer's guidance) for the libraries the
  # fuzzers drive, not only the harness; the fuzzer programs add
  # -fsanitize=fuzzer (libFuzzer's main) themselves (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
