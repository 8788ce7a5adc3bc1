# Plugin fix styles for Debian's stock libliggghts (registered at run time by
# gfPlugins::registerAll), and the DEM-only driver granularDEM.
add_library(granularPlugins SHARED
  src/plugin_registry.cpp
  src/register_all.cpp
  src/gf_fix_util.cpp
  src/gf_args.cpp
  src/gf_walls.cpp
  src/fix_wall_electrostatic.cpp
  src/fix_rolling_cdt.cpp
  src/fix_breakage_ghadiri.cpp)
target_include_directories(granularPlugins PUBLIC src ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(granularPlugins PUBLIC ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)

add_executable(granularDEM src/main_dem.cpp)
target_link_libraries(granularDEM PRIVATE granularPlugins)

# bench/coupleCfdTraffic: the MPI traffic of LIGGGHTS' own couple/cfd data
# exchange (doc/scaling.md); stock libliggghts only, no plugin styles
add_executable(coupleCfdTraffic bench/coupleCfdTraffic.cpp)
target_include_directories(coupleCfdTraffic PRIVATE ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(coupleCfdTraffic PRIVATE ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)
