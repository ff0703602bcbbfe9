# scenarios: the studies and the programs that run them.
#  - KneeSim::scenarios (src/, include/kneesim/): every chapter's study as
#    configuration -> run() -> result -> writers (LaxityStudy.h,
#    KneeFlexionStudy.h); installed and exported.
#  - scenarios_program (program/): what only programs do (child processes,
#    plot scripts); static, linked into the executables and tests, not installed.
#  - the executables (kneesim-*.cpp, one screen each): parse, run, write, report.
find_package(CLI11 2 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

file(GLOB STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB STUDY_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/kneesim/*.h)
add_library(scenarios SHARED ${STUDY_SOURCES} ${STUDY_HEADERS})
add_library(KneeSim::scenarios ALIAS scenarios)
set_target_properties(scenarios PROPERTIES OUTPUT_NAME kneesim_scenarios EXPORT_NAME scenarios
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Installed, the library finds its own dependencies (knee_plugin, cmc, analysis:
# the loading study calls analysis) beside itself, as cmc does; a consumer's
# RUNPATH covers only its direct dependencies.
set_target_properties(scenarios PROPERTIES INSTALL_RPATH "$ORIGIN")
target_include_directories(scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The located TOML field reader the model files use too (build-time only).
target_link_libraries(scenarios PUBLIC knee_plugin cmc
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:knee_plugin_toml_fields>)
if(TARGET analysis)
  target_link_libraries(scenarios PUBLIC analysis)
endif()
install(TARGETS scenarios EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

file(GLOB PROGRAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/program/*.cpp)
add_library(scenarios_program STATIC ${PROGRAM_SOURCES})
target_include_directories(scenarios_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # "program/ChildProcess.h"
add_library(KneeSim::program ALIAS scenarios_program)
target_link_libraries(scenarios_program PUBLIC scenarios viewer CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
# Where the plotting scripts are in this source tree (program/PlotScripts.cpp).
set_source_files_properties(program/PlotScripts.cpp PROPERTIES COMPILE_DEFINITIONS
  "KNEESIM_TOOLS_DIR=\"${PROJECT_SOURCE_DIR}/tools\"")

file(GLOB SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kneesim-*.cpp)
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
