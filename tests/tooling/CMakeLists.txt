# Checks of the tree itself: the layering rules (scripts/check_layers.py,
# with tests of its rules) and the formatting (scripts/check_format.sh).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME check_layers
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME check_layers_rules
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.py)
set_tests_properties(check_layers_rules PROPERTIES
  LABELS "unit;python" ENVIRONMENT "${XHMAP_PYTHON_TEST_ENV}")
add_test(NAME check_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(check_layers check_format PROPERTIES LABELS unit)
add_test(NAME rtps_guard
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/rtps_guard_test.py)
set_tests_properties(rtps_guard PROPERTIES LABELS "unit;python")
add_test(NAME run_all_figures
  COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/run_all_test.py)
set_tests_properties(run_all_figures PROPERTIES LABELS "unit;python")
