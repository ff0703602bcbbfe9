# signal: signal processing on sampled time series that both the controller
# (cmc: filtering its input trajectories) and the analysis library (filtering
# outputs) need. It sits below both so that neither depends on the other, and
# knows nothing of models, studies or Simbody. Library KneeSim::signal.
add_library(signal SHARED src/ZeroLagButterworth.cpp include/kneesim/ZeroLagButterworth.h)
add_library(KneeSim::signal ALIAS signal)
set_target_properties(signal PROPERTIES OUTPUT_NAME kneesim_signal EXPORT_NAME signal
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(signal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS signal EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
