# Post-processing tools (python/granularpost and the command-line
# scripts): python unittest, one ctest entry per test module, label unit.
# Needs /usr/bin/python3 with numpy and matplotlib (python3-numpy,
# python3-matplotlib); post_render also needs pvbatch (python3-paraview) and
# Xvfb, and is skipped inside python when they are absent.
# All at once: /usr/bin/python3 -m unittest discover -s tests/post -t .
set(GF_POST_TESTS stats profiles regime tools sweep trade render references fluidized_check
    honest paraview_files figures startup continuity attrition vibratedbed vibratedcase
    electrostatics radial roundpipe bend)
foreach(t ${GF_POST_TESTS})
  add_test(NAME post_${t}
           COMMAND /usr/bin/python3 -m unittest -v tests.post.test_${t}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(post_${t} PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;GF_ROOT=${CMAKE_SOURCE_DIR}")
endforeach()
# ParaView on a tiny real vertical-pipe run (case.foam and the particle
# series stepping together, time 0 readable, the rendered scene): about
# 40 s, needs the built solver, pvpython and Xvfb (skipped without them)
add_test(NAME post_paraview
         COMMAND /usr/bin/python3 -m unittest -v tests.post.test_paraview
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(post_paraview PROPERTIES LABELS tutorial TIMEOUT 600
                     ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;GF_ROOT=${CMAKE_SOURCE_DIR}")
