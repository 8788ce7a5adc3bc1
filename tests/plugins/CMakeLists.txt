# Plugin tests: GoogleTest unit tests of the formulas (label unit) and
# DEM-only scenes run through granularDEM by check_scene.py (label
# validation). See liggghts-plugins/doc/testing.md.
add_executable(pluginLawTests test_laws.cpp)
target_include_directories(pluginLawTests PRIVATE
  ${GF_ROOT}/liggghts-plugins/src)
target_link_libraries(pluginLawTests PRIVATE GTest::gtest_main)
gtest_discover_tests(pluginLawTests PROPERTIES LABELS unit)

add_executable(pluginRegistryTests test_registry.cpp)
target_link_libraries(pluginRegistryTests PRIVATE granularPlugins GTest::gtest)
gtest_discover_tests(pluginRegistryTests PROPERTIES LABELS unit)

set(GF_SCENES ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
foreach(check elec_modes elec_lambda0 elec_incline roll_plane roll_mesh roll_bend roll_match
        roll_heap roll_laws roll_clamp break_single break_mesh break_mass break_overlap break_restart
        break_slab break_slab_mesh break_start break_serial
        bad_input)
  add_test(NAME plugin_${check}
    COMMAND /usr/bin/python3 ${GF_SCENES}/check_scene.py ${check}
            --exe $<TARGET_FILE:granularDEM> --sdir ${GF_SCENES}
            --work ${CMAKE_CURRENT_BINARY_DIR}/scenes)
  set_tests_properties(plugin_${check} PROPERTIES LABELS validation)
endforeach()
