# Labels: unit (formulas, seconds), validation (physics against analytic or
# published targets, minutes), tutorial (shortened tutorial pipelines),
# stability (extremes of the numerical and physical settings, run-time guards).
include(GoogleTest)
add_subdirectory(plugins)
add_subdirectory(engine)
add_subdirectory(stability)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/post/CMakeLists.txt)
  add_subdirectory(post)
endif()
