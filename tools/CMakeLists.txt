# tools: the plotting scripts (plot_sto.py, plot_laxity.py, plot_cmc.py,
# plot_loading.py, plot_sensitivity.py, plot_gait.py, plot_pressure_map.py, their shared save() in plot_common.py and
# their reader sto.py; run by the programs' layer, scenarios/programs/program) and the
# analysis library KneeSim::analysis: general measurement and measured-data I/O
# that know no chapter or model (gait trials: OpenSim ExternalLoads, trial
# mapping, gait cycle, body weight; helical axes), on top of the signal
# processing library KneeSim::signal (signal/: filters; added by the top-level
# CMakeLists.txt before cmc). The chapters' protocols live in KneeSim::scenarios.
find_package(nlohmann_json 3 REQUIRED CONFIG)
# OpenSim ExternalLoads .xml files (ExternalLoadsFile.cpp); Debian libpugixml-dev.
find_package(pugixml 1.11 REQUIRED CONFIG)
file(GLOB ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/src/*.cpp)
file(GLOB ANALYSIS_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/include/kneesim/*.h)
add_library(analysis SHARED ${ANALYSIS_SOURCES} ${ANALYSIS_HEADERS})
add_library(KneeSim::analysis ALIAS analysis)
set_target_properties(analysis PROPERTIES OUTPUT_NAME kneesim_analysis EXPORT_NAME analysis
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(analysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/analysis/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(analysis PUBLIC knee_plugin signal PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen
  pugixml::pugixml tomlplusplus::tomlplusplus)
install(TARGETS analysis EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY analysis/include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Every script the programs run (scenarios/programs/program/PlotScripts.cpp finds them
# beside the installed models: share/kneesim/tools) and the modules they import.
install(PROGRAMS plot_sto.py plot_laxity.py plot_cmc.py plot_loading.py plot_sensitivity.py plot_gait.py
  plot_pressure_map.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/kneesim/tools)
install(FILES plot_common.py sto.py DESTINATION ${CMAKE_INSTALL_DATADIR}/kneesim/tools)
