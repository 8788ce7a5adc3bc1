# Labels: unit (formulas, seconds), validation (physics against analytic or
# published targets, minutes), tutorial (shortened tutorial pipelines).
include(GoogleTest)
add_subdirectory(plugins)
add_subdirectory(engine)
