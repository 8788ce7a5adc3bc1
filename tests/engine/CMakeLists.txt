# Engine validations (SPEC sections 1-4) and the shortened tutorial
# pipelines. Each runs a tutorial's Allrun, which checks its own target and
# prints PASS or FAIL; ctest passes on PASS.
set(GF_TUT ${GF_ROOT}/tutorials)
set(GF_WORK ${CMAKE_BINARY_DIR}/cases)
set(RUNCASE ${CMAKE_CURRENT_SOURCE_DIR}/runCase.sh)

function(gf_case_test name label timeout casedir)
  add_test(NAME ${name}
           COMMAND ${RUNCASE} ${casedir} ${GF_WORK}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                       ENVIRONMENT "GF_ROOT=${GF_ROOT}")
endfunction()

gf_case_test(validation_settlingSphere validation 600
             ${GF_TUT}/validation/settlingSphere)
gf_case_test(validation_packedBed validation 600
             ${GF_TUT}/validation/packedBed)
if(EXISTS ${GF_TUT}/validation/dropTest/Allrun)
  gf_case_test(validation_dropTest validation 600
               ${GF_TUT}/validation/dropTest)
endif()
gf_case_test(tutorial_verticalPipe_short tutorial 900
             ${GF_TUT}/pneumaticConveying/verticalPipe
             settleTime=0.05 endTime=0.02 writeInterval=0.01)
