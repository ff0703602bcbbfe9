# knee_plugin: the Simbody plugin (force elements, joints, meshes, model building).
# Sources are picked up by name: one header + one source per element.
file(GLOB KNEE_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB KNEE_PLUGIN_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/kneesim/*.h)
add_library(knee_plugin SHARED ${KNEE_PLUGIN_SOURCES} ${KNEE_PLUGIN_HEADERS})
add_library(KneeSim::knee_plugin ALIAS knee_plugin)
set_target_properties(knee_plugin PROPERTIES OUTPUT_NAME kneesim_knee_plugin
  EXPORT_NAME knee_plugin VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(knee_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The located TOML field reader (kneesim/detail/TomlFields.h) of the model
# files, which the study-file readers of scenarios share: a header-only target
# of its own, used at build time only (never installed or exported), so no
# target reaches into another's private sources.
add_library(knee_plugin_toml_fields INTERFACE)
target_include_directories(knee_plugin_toml_fields INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/toml_fields)
target_link_libraries(knee_plugin_toml_fields INTERFACE tomlplusplus::tomlplusplus SimTKcommon)
target_link_libraries(knee_plugin
  PUBLIC SimTKsimbody SimTKmath SimTKcommon
  PRIVATE assimp::assimp $<BUILD_INTERFACE:knee_plugin_toml_fields> Eigen3::Eigen)
# Consumers including Simbody headers must not define NDEBUG either (see top level).
target_compile_options(knee_plugin INTERFACE -UNDEBUG)
# Built-in models: the source tree's while it exists (running from a build
# tree), else the installed copy; $KNEESIM_MODEL_DIR overrides both. Defined
# on the one file that uses them, so the other objects do not depend on where
# the checkout lives (compiler caches hit across checkouts).
set_source_files_properties(src/ModelFile.cpp PROPERTIES COMPILE_DEFINITIONS
  "KNEESIM_INSTALLED_MODEL_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/kneesim/models\";KNEESIM_SOURCE_MODEL_DIR=\"${PROJECT_SOURCE_DIR}/models\"")
install(TARGETS knee_plugin EXPORT KneeSimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/kneesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
