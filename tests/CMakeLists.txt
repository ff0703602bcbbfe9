# tests: GoogleTest suites (test_<element>.cpp, one per element), Python checks
# (test_*.py) and Google Benchmark binaries (bench_*.cpp).
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED CONFIG)  # test_studies reads summary.json back
include(GoogleTest)
set(KNEESIM_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/reference" CACHE PATH
    "Measured reference data (read only, never copied into the repository)")
find_program(DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

# The tests' paths live in one object (support/TestPaths.cpp); everywhere else the
# KNEESIM_*_DIR macros are calls, so the objects do not depend on the checkout's
# location (support/TestPaths.h says why).
set_source_files_properties(support/TestPaths.cpp PROPERTIES COMPILE_DEFINITIONS
  "KNEESIM_PATH_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";KNEESIM_PATH_BINARY_DIR=\"${PROJECT_BINARY_DIR}\";KNEESIM_PATH_REFERENCE_DIR=\"${KNEESIM_REFERENCE_DIR}\"")
function(kneesim_use_test_paths target)
  target_sources(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/TestPaths.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE -include support/TestPaths.h)
  target_compile_definitions(${target} PRIVATE
    "KNEESIM_MODEL_DIR=::kneesim::test_paths::modelDir()"
    "KNEESIM_SOURCE_DIR=::kneesim::test_paths::sourceDir()"
    "KNEESIM_REFERENCE_DIR=::kneesim::test_paths::referenceDir()"
    "KNEESIM_SCENARIO_DIR=::kneesim::test_paths::scenarioDir()"
    "KNEESIM_TEST_TMP_DIR=::kneesim::test_paths::testTmpDir()")
endfunction()

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(TEST_SOURCES)
# support/AllocationCounter.cpp: the heap-allocation counter of the hot-path
# tests (replaces malloc in this binary, or hooks ASan's allocator).
# fuzz/*Input.cpp: the fuzz targets' input functions, replayed on the seeds
# and regressions by test_fuzz_inputs.cpp in every build.
set(FUZZ_INPUT_SOURCES fuzz/ScratchFiles.cpp fuzz/ModelFileInput.cpp fuzz/StoInput.cpp fuzz/MeshInput.cpp
  fuzz/ExternalLoadsXmlInput.cpp)
# program/SpawnedProgram.cpp: the built programs run as child processes (no shell).
add_executable(kneesim_tests ${TEST_SOURCES} support/AllocationCounter.cpp ${FUZZ_INPUT_SOURCES}
  program/SpawnedProgram.cpp)
target_include_directories(kneesim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kneesim_tests PRIVATE knee_plugin analysis cmc scenarios scenarios_program viewer
  nlohmann_json::nlohmann_json GTest::gtest_main loading_diagnostics)
kneesim_use_test_paths(kneesim_tests)
add_dependencies(kneesim_tests kneesim-loading kneesim-gait-report kneesim-cmc kneesim-pressure-map)  # the tests that run them (test_kneesim_*.cpp, test_gait_report.cpp)
gtest_discover_tests(kneesim_tests DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 900 ENVIRONMENT "KNEESIM_REFERENCE_DIR=${KNEESIM_REFERENCE_DIR}")
endif()

file(GLOB PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(py ${PY_TESTS})
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME py.${name} COMMAND ${DEBIAN_PYTHON3} ${py}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(py.${name} PROPERTIES ENVIRONMENT
    "KNEESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};KNEESIM_REFERENCE_DIR=${KNEESIM_REFERENCE_DIR};KNEESIM_BINARY_DIR=${PROJECT_BINARY_DIR}")
endforeach()

# No issue numbers or branch names in the tracked files (CONTRIBUTING.md, "Documents").
add_test(NAME data.repository_text
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_repository_text.py ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

if(KNEESIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  if(BENCH_SOURCES)
    add_executable(kneesim_bench ${BENCH_SOURCES})
    target_link_libraries(kneesim_bench PRIVATE knee_plugin cmc scenarios benchmark::benchmark_main)
    if(TARGET analysis)
      target_link_libraries(kneesim_bench PRIVATE analysis)
    endif()
    kneesim_use_test_paths(kneesim_bench)
  endif()
endif()

if(KNEESIM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Packaging: a separate project finds the installed KneeSim and runs.
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 900)

# The zero-lag Butterworth against scipy (butter + sosfiltfilt/filtfilt): a
# small program writes kneesim's output, the script compares.
add_executable(zero_lag_butterworth_dump zero_lag_butterworth_dump.cpp)
target_link_libraries(zero_lag_butterworth_dump PRIVATE signal)
add_test(NAME py.compare_zero_lag_butterworth_scipy
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/compare_zero_lag_butterworth_scipy.py
                 $<TARGET_FILE:zero_lag_butterworth_dump>)
# The program layer (scenarios/programs/program): unit tests of its parts and
# end-to-end runs of the built programs as child processes (RELIABILITY.md).
# A binary of its own, so work on the program layer does not rebuild the suite.
file(GLOB PROGRAM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/program/*.cpp)
if(PROGRAM_TEST_SOURCES)
  add_executable(kneesim_program_tests ${PROGRAM_TEST_SOURCES})
  target_link_libraries(kneesim_program_tests PRIVATE KneeSim::program nlohmann_json::nlohmann_json GTest::gtest_main)
  kneesim_use_test_paths(kneesim_program_tests)
  # The end-to-end tests run the programs: build them first.
  add_dependencies(kneesim_program_tests kneesim-cmc kneesim-laxity kneesim-passive-envelope kneesim-loading
                   kneesim-gait kneesim-pressure-map kneesim-view)
  gtest_discover_tests(kneesim_program_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endif()

# The sources follow .clang-format (CONTRIBUTING.md); clang-format 14 from Debian.
find_program(KNEESIM_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(KNEESIM_CLANG_FORMAT)
  add_test(NAME format.clang_format
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${KNEESIM_CLANG_FORMAT}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
endif()

# Diagnostics (not tests): programs that measure something a study's result
# depends on, run by hand (tests/diagnostics/README.md).
add_library(loading_diagnostics STATIC diagnostics/ShankForceBalance.cpp diagnostics/PassiveTendonMomentArm.cpp)
target_link_libraries(loading_diagnostics PUBLIC KneeSim::knee_plugin KneeSim::scenarios PRIVATE Eigen3::Eigen)
add_executable(loading_shear_diagnostic diagnostics/loading_shear_diagnostic.cpp)
target_link_libraries(loading_shear_diagnostic PRIVATE loading_diagnostics KneeSim::scenarios)
add_executable(pt_moment_arm_passive diagnostics/pt_moment_arm_passive.cpp)
target_link_libraries(pt_moment_arm_passive PRIVATE loading_diagnostics KneeSim::scenarios)
add_executable(gait_inverse_dynamics diagnostics/gait_inverse_dynamics.cpp)
target_link_libraries(gait_inverse_dynamics PRIVATE KneeSim::scenarios)
add_executable(gait_force_delivery diagnostics/gait_force_delivery.cpp)
target_link_libraries(gait_force_delivery PRIVATE KneeSim::scenarios)
add_executable(gait_ml_balance diagnostics/gait_ml_balance.cpp)
target_link_libraries(gait_ml_balance PRIVATE loading_diagnostics KneeSim::scenarios)
add_executable(gait_acceleration_prediction diagnostics/gait_acceleration_prediction.cpp)
target_link_libraries(gait_acceleration_prediction PRIVATE KneeSim::scenarios)
add_executable(gait_cocontraction diagnostics/gait_cocontraction.cpp)
target_link_libraries(gait_cocontraction PRIVATE KneeSim::scenarios)

# The 3-D viewer headless: Xvfb on a free display, a short CMC
# run, kneesim-view --snapshot, the picture checked (tests/viewer/check_snapshot.py).
# SKIP (77) when Xvfb, xwd or convert is missing.
add_test(NAME viewer.snapshot
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/check_snapshot.py
                 --cmc $<TARGET_FILE:kneesim-cmc> --view $<TARGET_FILE:kneesim-view>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/viewer_snapshot)
set_tests_properties(viewer.snapshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
