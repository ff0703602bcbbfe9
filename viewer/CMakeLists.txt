# viewer: the 3-D view of a KneeModel on Simbody's Visualizer (KneeSim::viewer).
# A target of its own, not part of knee_plugin: it is the only code that starts
# the simbody-visualizer process and needs a display, so the plugin, cmc and the
# studies stay free of it, and a program that is not visualizing never loads it
# into its per-step code (the studies only see an optional frame callback).
#  - KneeScene: what is drawn (body-fixed decorations + a per-frame generator);
#  - ViewerWindow: the Visualizer (search path, display check, camera, live frames);
#  - Replay: a recorded run (knee_plugin's StatesReplay) played with the Visualizer's menus and sliders.
file(GLOB VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB VIEWER_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/kneesim/*.h)
add_library(viewer SHARED ${VIEWER_SOURCES} ${VIEWER_HEADERS})
add_library(KneeSim::viewer ALIAS viewer)
set_target_properties(viewer PROPERTIES OUTPUT_NAME kneesim_viewer EXPORT_NAME viewer
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} INSTALL_RPATH "$ORIGIN")
target_include_directories(viewer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(viewer PUBLIC knee_plugin)
# Debian installs the Visualizer's GUI under libexec as simbody-visualizer (Simbody
# looks for simbody-visualizer_d in its own install dirs; ../shared/NOTES.md). Found
# at configure time; defined on the one file that uses it.
find_program(KNEESIM_SIMBODY_VISUALIZER NAMES simbody-visualizer
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/simbody/libexec /usr/libexec/simbody /usr/lib/simbody/libexec
  NO_DEFAULT_PATH)
if(NOT KNEESIM_SIMBODY_VISUALIZER)
  set(KNEESIM_SIMBODY_VISUALIZER "")
  message(STATUS "simbody-visualizer not found: --visualize and kneesim-view will report it at run time")
endif()
set_source_files_properties(src/ViewerWindow.cpp PROPERTIES COMPILE_DEFINITIONS
  "KNEESIM_SIMBODY_VISUALIZER=\"${KNEESIM_SIMBODY_VISUALIZER}\"")
install(TARGETS viewer EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
