# CLI tests: bash scripts that run the swc executable. Each gets the binary and the source
# directory as arguments and works in a fresh temporary directory.
find_program(BASH_PROGRAM bash REQUIRED)

function(swc_cli_test name script)
  add_test(NAME cli.${name}
           COMMAND ${BASH_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:swc_cli>
                   ${PROJECT_SOURCE_DIR} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 300 LABELS cli)
endfunction()

swc_cli_test(help help_test.sh)
swc_cli_test(simulate_fig5_dop853 simulate_test.sh dop853)
swc_cli_test(simulate_fig5_cvodes simulate_test.sh cvodes)
swc_cli_test(numerical_failure numerical_failure_test.sh)
swc_cli_test(bad_input bad_input_test.sh)
swc_cli_test(batch batch_test.sh)
swc_cli_test(fix_surface fix_surface_test.sh)
swc_cli_test(region region_test.sh)
swc_cli_test(sweep sweep_test.sh)
swc_cli_test(optimize optimize_test.sh)
swc_cli_test(verify verify_test.sh)
swc_cli_test(fixed_point fixed_point_test.sh)
swc_cli_test(floquet floquet_test.sh)
swc_cli_test(continue continue_test.sh)
swc_cli_test(model_kinds model_kinds_test.sh)
swc_cli_test(rimless_wheel rimless_wheel_test.sh)
swc_cli_test(five_link five_link_test.sh)
swc_cli_test(tree tree_test.sh)
swc_cli_test(orbit_controller orbit_controller_test.sh)
swc_cli_test(paths paths_test.sh)
swc_cli_test(csv_input csv_input_test.sh)
