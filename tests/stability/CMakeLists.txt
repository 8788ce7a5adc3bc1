# Stability at the extremes (label stability): each group runs short coupled
# cases at one extreme and asserts finite state, no particle lost, bounded
# kinetic energy and closed budgets; 'refuse' asserts that an unstable DEM
# step is refused at start with the computed limit. See extremes.py.
foreach(group demStep restitution stiffness quiescent packedFloor gasStep lambda10 refuse)
  add_test(NAME stability_${group}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/extremes.py
                   --work ${CMAKE_BINARY_DIR}/cases/stability ${group})
  set_tests_properties(stability_${group} PROPERTIES LABELS stability TIMEOUT 600
                       ENVIRONMENT "GF_ROOT=${GF_ROOT};PYTHONPATH=${GF_ROOT}/python")
endforeach()
