# Post-processing tools (python/granularpost and the command-line
# scripts): python unittest, one ctest entry per test module, label unit.
# Needs /usr/bin/python3 with numpy and matplotlib (python3-numpy,
# python3-matplotlib); post_render also needs pvbatch (python3-paraview) and
# Xvfb, and is skipped inside python when they are absent.
# All at once: /usr/bin/python3 -m unittest discover -s tests/post -t .
set(GF_POST_TESTS stats profiles regime tools sweep trade render references fluidized_check
    honest figures)
foreach(t ${GF_POST_TESTS})
  add_test(NAME post_${t}
           COMMAND /usr/bin/python3 -m unittest -v tests.post.test_${t}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(post_${t} PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python")
endforeach()
