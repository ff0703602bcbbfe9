# kneesim: whole-limb musculoskeletal dynamics co-simulated with knee soft-tissue
# mechanics on Simbody. See README.md.
cmake_minimum_required(VERSION 3.20)
project(KneeSim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Debian's Simbody 3.7 is built without NDEBUG and some State members exist only
# then: code compiled with -DNDEBUG segfaults in realizeTopology() as soon as a
# custom Force allocates a cache entry (../shared/NOTES.md). Strip NDEBUG from
# every build type and undefine it explicitly (the -U comes after the -D).
foreach(cfg "" _RELEASE _RELWITHDEBINFO _MINSIZEREL _DEBUG)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS${cfg} "${CMAKE_CXX_FLAGS${cfg}}")
endforeach()
add_compile_options(-UNDEBUG)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
# Ipopt: the static optimizer of Computed Muscle Control (cmc/).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

option(KNEESIM_BUILD_TESTS "Build the test suite" ON)
option(KNEESIM_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
# KNEESIM_SANITIZE (ASan + UBSan) and KNEESIM_BUILD_FUZZERS (libFuzzer targets).
include(cmake/Sanitizers.cmake)

# Where installed programs and tests find the built-in model data.
set(KNEESIM_INSTALL_MODELDIR "${CMAKE_INSTALL_DATADIR}/kneesim/models")

add_subdirectory(knee_plugin)
add_subdirectory(tools/signal)  # below both cmc and analysis
add_subdirectory(viewer)
add_subdirectory(cmc)
add_subdirectory(tools)
add_subdirectory(scenarios)

# Python bindings (python/README.md): pybind11 against Debian's python3 (the
# pyenv python3 on PATH cannot see Debian's numpy). ON by default when both are
# found; the sanitizer build turns it off (tools/run_sanitizer_tests.sh).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the python3 the kneesim module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(KNEESIM_PYTHON_DEFAULT ON)
else()
  set(KNEESIM_PYTHON_DEFAULT OFF)
endif()
option(KNEESIM_PYTHON "Build the Python module kneesim (pybind11)" ${KNEESIM_PYTHON_DEFAULT})
if(KNEESIM_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "KNEESIM_PYTHON needs Python3 (Interpreter, Development.Module) and pybind11 "
                        "(Debian: python3-dev pybind11-dev)")
  endif()
endif()

if(KNEESIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KNEESIM_PYTHON)
  add_subdirectory(python)  # after tests/: its pytest suite is a CTest test
endif()

install(DIRECTORY models/ DESTINATION ${KNEESIM_INSTALL_MODELDIR})

# CMake package: find_package(KneeSim) then link KneeSim::knee_plugin.
install(EXPORT KneeSimTargets NAMESPACE KneeSim::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/KneeSim)
configure_package_config_file(cmake/KneeSimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/KneeSimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/KneeSim
  PATH_VARS KNEESIM_INSTALL_MODELDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/KneeSimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/KneeSimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/KneeSimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/KneeSim)
