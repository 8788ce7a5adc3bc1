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
# the continuity equation's displacement term (d eps/dt): a layer of beads
# moved at a prescribed speed through gas at rest in a closed-bottom column,
# face fluxes against the closed form; with the diagnostic
# dropDdtVoidFraction yes they are zero (seconds)
gf_case_test(validation_pistonColumn validation 300
             ${GF_TUT}/validation/pistonColumn)
gf_case_test(tutorial_verticalPipe_short tutorial 900
             ${GF_TUT}/pneumaticConveying/verticalPipe
             settleTime=0.05 endTime=0.02 writeInterval=0.01)

add_test(NAME validation_momentumBox
         COMMAND ${RUNCASE} ${GF_TUT}/validation/momentumBox ${GF_WORK}/validation_momentumBox)
add_test(NAME validation_fluidizedBed
         COMMAND ${RUNCASE} ${GF_TUT}/validation/fluidizedBed ${GF_WORK}/validation_fluidizedBed)
add_test(NAME validation_parallelConsistency
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runParallelCase.sh ${GF_TUT}/validation ${GF_WORK}/validation_parallel)
add_test(NAME tutorial_restartRoundTrip
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restartRoundTrip.sh ${GF_WORK}/tutorial_restart)
add_test(NAME tutorial_hysteresis_short
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hysteresisShort.sh ${GF_WORK}/tutorial_hysteresis)
set_tests_properties(tutorial_hysteresis_short PROPERTIES LABELS tutorial TIMEOUT 900
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
add_test(NAME stability_guardTrip
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/guardTrip.sh ${GF_WORK}/stability_guardTrip)
set_tests_properties(validation_momentumBox validation_fluidizedBed validation_parallelConsistency
                     PROPERTIES LABELS validation TIMEOUT 1800 ENVIRONMENT "GF_ROOT=${GF_ROOT}")
set_tests_properties(tutorial_restartRoundTrip PROPERTIES LABELS tutorial TIMEOUT 900
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
set_tests_properties(stability_guardTrip PROPERTIES LABELS stability TIMEOUT 900
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# the solver log's OpenFOAM conventions (foamLog), size and solverInfo
add_test(NAME tutorial_solverLog
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/solverLog.sh ${GF_WORK}/tutorial_solverLog)
set_tests_properties(tutorial_solverLog PROPERTIES LABELS tutorial TIMEOUT 600
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# the fluidized-bed and parallel cases use both cores themselves
set_tests_properties(validation_fluidizedBed validation_parallelConsistency
                     PROPERTIES RUN_SERIAL TRUE)
# the bend scene (SPEC 7 E): 0.05 s of periodic flow, then 0.01 s with the
# closed top, the side opening and breakage, at 20 m/s so that particles
# break within it; the opening 0.3 m below the top (outletGap), where the
# lifted block of particles is by then, so that particles leave through it
# (the Allrun's own checks: mass balance with outlet and fines to 1e-12, no
# lost atoms, every event logged, W'(t) monotone, the fit of D with its
# residuals, the conveying checks that apply)
gf_case_test(tutorial_attritionBend_short tutorial 600
             ${GF_TUT}/pneumaticConveying/attritionBend
             settleTime=0.05 bendTime=0.05 endTime=0.06 writeInterval=0.01 bendSample=0.0005
             Ugas=20 outletGap=0.3)
# the vibrated liquid-fluidized bed (SPEC 7 F): 400 beads, 1.6 s of flow
# with the base at 2 Hz; its Allrun checks the beads, the base's motion,
# the void fraction's volume and runs the analysis chain
gf_case_test(tutorial_vibratedBed_short tutorial 600
             ${GF_TUT}/vibratedBed
             nParticles=400 settleTime=0.15 endTime=1.6 writeInterval=0.4
             baseFrequency=2 analysisDiscard=0.02 analysisWindow=0.5 analysisWindows=2 analysisHeights=0.005,0.01)
# the vibrated bed resumed: a split run against a continuous one, the
# base's phase continuous
add_test(NAME tutorial_vibratedRestart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vibratedRestart.sh ${GF_WORK}/tutorial_vibratedRestart)
set_tests_properties(tutorial_vibratedRestart PROPERTIES LABELS tutorial TIMEOUT 900
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
gf_case_test(tutorial_horizontalPipe_short tutorial 900
             ${GF_TUT}/pneumaticConveying/horizontalPipe
             settleTime=0.05 endTime=0.02 writeInterval=0.01)
add_test(NAME validation_periodicNeighbourhood
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/periodicNeighbourhood.sh ${GF_WORK}/validation_periodicNeighbourhood)
set_tests_properties(validation_periodicNeighbourhood PROPERTIES LABELS validation TIMEOUT 600
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# the exact divided void fraction's geometry (header-only, no OpenFOAM)
add_executable(sphereBoxTests test_sphere_box.cpp)
target_include_directories(sphereBoxTests PRIVATE
  ${GF_ROOT}/coupling/voidFractionModels/divided)
target_link_libraries(sphereBoxTests PRIVATE GTest::gtest_main)
gtest_discover_tests(sphereBoxTests PROPERTIES LABELS unit)
# what a user sees on reruns, changed parameters, bad keys, kills, a full
# disk, a LIGGGHTS error, a second Allrun, -help, a copied-out case
add_test(NAME tutorial_honestRuns
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/honestRuns.sh ${GF_WORK}/tutorial_honestRuns)
set_tests_properties(tutorial_honestRuns PROPERTIES LABELS tutorial TIMEOUT 900
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# the inclined pipe with wall electrostatics from its few-line parameter set
# on the family's pipe case: settles, 0.2 s of gas at Lambda 1, every
# particle kept (the case's own check)
gf_case_test(tutorial_inclinedPipe_short tutorial 900
             ${GF_TUT}/pneumaticConveying/inclinedPipe
             settleTime=0.05 endTime=0.2 writeInterval=0.1)
# scenes C and D (issue 20): the wall-electrostatic tutorials on 0.2 s of
# gas, their Allrun's checks (every particle kept, the group's
# electrostatic force = Lambda M g or the twowalls law over the dumped
# positions to 1e-10, the particles' momentum budget with that force to
# 1e-10, Q* within the continuity bound), then each check made to fail
foreach(scene electrostaticInclined electrostaticVertical)
  add_test(NAME tutorial_${scene}_short
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/electrostaticShort.sh
                   ${GF_TUT}/pneumaticConveying/${scene} ${GF_WORK}/tutorial_${scene}_short
                   settleTime=0.05 endTime=0.2 writeInterval=0.1)
  set_tests_properties(tutorial_${scene}_short PROPERTIES LABELS tutorial TIMEOUT 900
                       ENVIRONMENT "GF_ROOT=${GF_ROOT}")
endforeach()
# outsideMesh remove: beads leaving through an open top are deleted and
# listed in removed.dat (serial in segments, resumed, and on two ranks);
# the default, stop, stops with the id
add_test(NAME stability_outsideMeshRemove
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outsideMeshRemove.sh ${GF_WORK}/stability_outsideMeshRemove)
set_tests_properties(stability_outsideMeshRemove PROPERTIES LABELS stability TIMEOUT 600
                     RUN_SERIAL TRUE ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# forceModels and its pairing: bad names list the valid ones, inconsistent
# lists the valid combinations; a list equals its modelType shorthand
add_test(NAME stability_forceModelsInput
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/forceModelsInput.sh ${GF_WORK}/stability_forceModelsInput)
set_tests_properties(stability_forceModelsInput PROPERTIES LABELS stability TIMEOUT 600
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# fix couple/granular's per-DEM-step drag through demEngine (no OpenFOAM)
add_executable(coupleDragTests test_couple_drag.cpp
               ${GF_ROOT}/coupling/demInterface/demEngine.cpp
               ${GF_ROOT}/coupling/demInterface/fix_couple_granular.cpp)
target_include_directories(coupleDragTests PRIVATE ${GF_ROOT}/coupling/demInterface)
target_link_libraries(coupleDragTests PRIVATE granularPlugins GTest::gtest)
gtest_discover_tests(coupleDragTests PROPERTIES LABELS unit)
# the conveying start-up (SPEC 7, issue 19): seeded random insertion, the
# vertical pipe's temporary floor during the settling and gone at the gas
# start (and after a restart), one contact network of >= 95 % of the
# particles, not a lattice, another seed another packing
add_test(NAME tutorial_startupPacking
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/startupPacking.sh ${GF_WORK}/tutorial_startupPacking)
set_tests_properties(tutorial_startupPacking PROPERTIES LABELS tutorial TIMEOUT 1200
                     ENVIRONMENT "GF_ROOT=${GF_ROOT};PYTHONPATH=${GF_ROOT}/python")
# the 3-D round pipe (issue 18 item 1): the divided void fraction's solid
# volume on the O-grid's cells to 1e-6 (400 particles at random, through
# the wall's polygon and the block interfaces; about 30 s), and the
# tutorial's pipeline at reduced size (2000 particles in a 0.25 m pipe,
# 0.05 s settling on the temporary floor, 0.01 s of gas; 1-3 minutes)
add_test(NAME validation_roundPipeConservation
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/roundPipeConservation.sh ${GF_WORK}/validation_roundPipeConservation)
set_tests_properties(validation_roundPipeConservation PROPERTIES LABELS validation TIMEOUT 600
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
# the round pipe's wall electrostatics option (mode cylinder): Lambda 5
# moves the particles toward the wall, Lambda 0 does not (about 15 s)
add_test(NAME validation_roundPipeElectrostatics
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/roundPipeElectrostatics.sh ${GF_WORK}/validation_roundPipeElectrostatics)
set_tests_properties(validation_roundPipeElectrostatics PROPERTIES LABELS validation TIMEOUT 600
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
gf_case_test(tutorial_roundPipe3D_short tutorial 900
             ${GF_TUT}/pneumaticConveying/roundPipe3D
             nParticles=2000 pipeLength=0.25 nCellsAxial=62 settleTime=0.05
             endTime=0.01 writeInterval=0.005)
# parallel from the case (issue 18): the vertical pipe with caseParameters
# nProcs 2 (decomposeParDict written by the case, decomposePar, mpirun -np 2,
# reconstructPar) against the serial run, positions by id within 1e-9 d over
# a short window; and the restart round trip on 2 ranks. Both use both
# cores. The long window (flow rates within their noise over 2 s of gas,
# serial 12 min, 2 ranks over an hour on this loaded 2-core machine) is
# not in the default set: configure with
# -DGF_LONG_TESTS=ON to register tutorial_parallelPipe_long (label long)
add_test(NAME tutorial_parallelPipe
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallelPipe.sh ${GF_WORK}/tutorial_parallelPipe short)
add_test(NAME tutorial_parallelPipe_horizontal
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallelPipe.sh ${GF_WORK}/tutorial_parallelPipe_horizontal short horizontalPipe)
# 4 ranks (oversubscribed on 2 cores: correctness, not speed): the round
# pipe from a dispersed start, 250 sections (62/63 a rank, the fluid's cuts
# inside the DEM's slabs), particles at every cut, over the wall polygon and
# across the periodic ends (about 4 min)
add_test(NAME tutorial_parallelPipe_roundPipe3D_np4
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallelPipe.sh ${GF_WORK}/tutorial_parallelPipe_roundPipe3D_np4 short roundPipe3D 4)
add_test(NAME tutorial_restartRoundTrip_np2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restartRoundTrip.sh ${GF_WORK}/tutorial_restart_np2 2)
set_tests_properties(tutorial_parallelPipe tutorial_parallelPipe_horizontal
                     tutorial_parallelPipe_roundPipe3D_np4 tutorial_restartRoundTrip_np2
                     PROPERTIES LABELS tutorial TIMEOUT 1200 RUN_SERIAL TRUE
                     ENVIRONMENT "GF_ROOT=${GF_ROOT}")
option(GF_LONG_TESTS "register the hours-long tests (label long)" OFF)
if(GF_LONG_TESTS)
  add_test(NAME tutorial_parallelPipe_long
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallelPipe.sh ${GF_WORK}/tutorial_parallelPipe_long long)
  set_tests_properties(tutorial_parallelPipe_long
                       PROPERTIES LABELS long TIMEOUT 14400 RUN_SERIAL TRUE
                       ENVIRONMENT "GF_ROOT=${GF_ROOT}")
endif()
