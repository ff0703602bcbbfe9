# scenarios: the studies and the programs that run them, one folder per
# responsibility (ARCHITECTURE.md):
#  - core/: what every study shares: stop token and outcome (StudyRun.h), the
#    one way to change a model (ModelOverride.h), the sweep runner, and the
#    private readers and formatters of study files and reports (core/src);
#  - laxity/ (Chapter 3), knee_flexion/ (Chapter 4: the CMC task, the loading
#    study and its sweep), gait/ (Chapter 5 and its report), pressure_maps/
#    (maps of a finished run, used by the loading and gait reports): each a
#    configuration -> run() -> result -> writers;
#  all of them one library, KneeSim::scenarios, installed and exported
#  (headers as kneesim/<Name>.h);
#  - programs/: the program layer (programs/program/: scenarios_program, what
#    only programs do: child processes, plot scripts, results folders, signals;
#    static, not installed) and the thin mains (programs/kneesim-*.cpp).
find_package(CLI11 2 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

set(STUDY_PARTS core laxity knee_flexion gait pressure_maps)
set(STUDY_SOURCES "")
set(STUDY_HEADERS "")
foreach(part ${STUDY_PARTS})
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/src/*.cpp)
  file(GLOB part_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/include/kneesim/*.h
                                           ${CMAKE_CURRENT_SOURCE_DIR}/${part}/src/*.h)
  list(APPEND STUDY_SOURCES ${part_sources})
  list(APPEND STUDY_HEADERS ${part_headers})
endforeach()
add_library(scenarios SHARED ${STUDY_SOURCES} ${STUDY_HEADERS})
add_library(KneeSim::scenarios ALIAS scenarios)
set_target_properties(scenarios PROPERTIES OUTPUT_NAME kneesim_scenarios EXPORT_NAME scenarios
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Installed, the library finds its own dependencies (knee_plugin, cmc, analysis:
# the loading study calls analysis) beside itself, as cmc does; a consumer's
# RUNPATH covers only its direct dependencies.
set_target_properties(scenarios PROPERTIES INSTALL_RPATH "$ORIGIN")
foreach(part ${STUDY_PARTS})
  target_include_directories(scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${part}/include>)
  install(DIRECTORY ${part}/include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
target_include_directories(scenarios PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The studies' private helpers (study-file reader, report formatting) live in
# core/src and are shared by every part of this one library.
target_include_directories(scenarios PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/src)
# The located TOML field reader the model files use too (build-time only).
target_link_libraries(scenarios PUBLIC knee_plugin cmc
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:knee_plugin_toml_fields>)
if(TARGET analysis)
  target_link_libraries(scenarios PUBLIC analysis)
endif()
install(TARGETS scenarios EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

file(GLOB PROGRAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/programs/program/*.cpp)
add_library(scenarios_program STATIC ${PROGRAM_SOURCES})
target_include_directories(scenarios_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/programs)  # "program/ChildProcess.h"
add_library(KneeSim::program ALIAS scenarios_program)
target_link_libraries(scenarios_program PUBLIC scenarios viewer CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
# Where the plotting scripts are in this source tree (programs/program/PlotScripts.cpp).
set_source_files_properties(programs/program/PlotScripts.cpp PROPERTIES COMPILE_DEFINITIONS
  "KNEESIM_TOOLS_DIR=\"${PROJECT_SOURCE_DIR}/tools\"")

file(GLOB SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/programs/kneesim-*.cpp)
foreach(src ${SCENARIO_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scenarios_program CLI11::CLI11)
  # Installed, a program finds the kneesim libraries in the prefix's lib folder
  # relative to itself (bin/../lib), wherever the prefix is.
  file(RELATIVE_PATH bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
