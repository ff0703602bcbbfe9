# cmc: Computed Muscle Control (seed Appendix C). Library KneeSim::cmc.
file(GLOB CMC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB CMC_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/kneesim/*.h)
add_library(cmc SHARED ${CMC_SOURCES} ${CMC_HEADERS})
add_library(KneeSim::cmc ALIAS cmc)
set_target_properties(cmc PROPERTIES OUTPUT_NAME kneesim_cmc EXPORT_NAME cmc
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(cmc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# signal: the zero-lag Butterworth that TimeSeriesColumns filters inputs with
# (a controller depends on signal processing, never on the analysis library).
target_link_libraries(cmc PUBLIC knee_plugin PRIVATE signal PkgConfig::IPOPT Eigen3::Eigen)
# The installed cmc finds libkneesim_signal beside itself: a program's
# RUNPATH does not serve a library's own dependencies, and programs that use
# only cmc do not load signal themselves (--as-needed drops it).
set_target_properties(cmc PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS cmc EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
