# Labels: unit (formulas, seconds), validation (physics against analytic or
# published targets, minutes), tutorial (shortened tutorial pipelines).
include(GoogleTest)
add_subdirectory(plugins)
add_subdirectory(engine)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/post/CMakeLists.txt)
  add_subdirectory(post)
endif()
