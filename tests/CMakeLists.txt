# GoogleTest suites, one per module, registered with CTest. Test data paths come in
# through compile definitions (no working-directory assumptions).
find_package(GTest REQUIRED)
include(GoogleTest)

function(radarcal_test name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_link_libraries(${name} PRIVATE radarcal GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RADARCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RADARCAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    RADARCAL_BINARY="$<TARGET_FILE:radarcal_cli>")
  add_dependencies(${name} radarcal_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

radarcal_test(angles_test)
radarcal_test(geodesy_test)
radarcal_test(io_test)
radarcal_test(io_formats_test)
radarcal_test(cli_bad_input_test)
radarcal_test(sim_test)
radarcal_test(epoch_average_test)
radarcal_test(cost_functions_test)
radarcal_test(batch_test)
radarcal_test(crlb_test)
radarcal_test(study_test)
radarcal_test(cli_test)
radarcal_test(option_table_test)
radarcal_test(noise_test)
radarcal_test(initialization_test)
radarcal_test(clutter_mixture_test)
radarcal_test(diagnostics_test)
radarcal_test(plan_test)
radarcal_test(scene_test)
radarcal_test(association_test)
radarcal_test(telemetry_test)
radarcal_test(information_test)
# The command line's text helpers (flag suggestions, wrapping, progress bar).
radarcal_test(cli_text_test ${PROJECT_SOURCE_DIR}/tools/radarcal/text_util.cc)
target_include_directories(cli_text_test PRIVATE
  ${PROJECT_SOURCE_DIR}/tools/radarcal)

# The Python tools run under Debian's /usr/bin/python3 (numpy, pandas, matplotlib).
add_test(NAME plot_study_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_study_smoke.sh $<TARGET_FILE:radarcal_cli>
          ${PROJECT_SOURCE_DIR})
add_test(NAME plot_routes_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_routes_smoke.sh $<TARGET_FILE:radarcal_cli>
          ${PROJECT_SOURCE_DIR})
add_test(NAME plot_plan_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_plan_smoke.sh $<TARGET_FILE:radarcal_cli>
          ${PROJECT_SOURCE_DIR})

# The README's table of output files against what the commands write, and one
# schema_version everywhere (tests/output_schema_check.py).
add_test(NAME output_schema
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_schema_check.py
          $<TARGET_FILE:radarcal_cli> ${PROJECT_SOURCE_DIR})

# Layers, include cycles and function length (tests/code_structure_check.py).
add_test(NAME code_structure
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/code_structure_check.py
          --layers --function_length 80 ${PROJECT_SOURCE_DIR})
radarcal_test(azimuth_model_test)
