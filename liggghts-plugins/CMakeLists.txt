# placeholder, replaced by the plugin library build
add_library(granularPlugins SHARED src/plugin_registry.cpp)
target_include_directories(granularPlugins PUBLIC src ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(granularPlugins PUBLIC ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)
