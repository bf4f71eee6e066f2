# Unscented Kalman filter (Eigen only), the paper's UKF experiment and the
# filter's command-line tools.
xhmap_add_library(NAME xhmap_ukf
  SOURCES sigma_points.cpp stereo_models.cpp unscented_kalman_filter.cpp
  PUBLIC xhmap_geometry Eigen3::Eigen)

# The cores of xhmap-ukf-filter and xhmap-ukf-sim, testable in-process.
xhmap_add_library(NAME xhmap_ukf_tools
  SOURCES filter_csv.cpp paper_experiment.cpp paper_monte_carlo.cpp
  PUBLIC xhmap_ukf
  PRIVATE xhmap_text)

# Their command lines (CLI11).
add_library(xhmap_ukf_command_line STATIC filter_csv_command_line.cpp)
target_link_libraries(xhmap_ukf_command_line PUBLIC xhmap_ukf_tools xhmap_command_line)
xhmap_target_warnings(xhmap_ukf_command_line)

xhmap_add_library(NAME xhmap_ukf_plot
  SOURCES plot.cpp
  PUBLIC OpenCV::core
  PRIVATE OpenCV::imgproc)

add_executable(xhmap-ukf-filter ukf_filter_main.cpp)
target_link_libraries(xhmap-ukf-filter PRIVATE xhmap_ukf_command_line xhmap_program)
xhmap_target_warnings(xhmap-ukf-filter)

add_executable(xhmap-ukf-sim ukf_sim_main.cpp)
target_link_libraries(xhmap-ukf-sim PRIVATE xhmap_ukf_command_line xhmap_ukf_plot xhmap_program
                                            OpenCV::imgcodecs)
xhmap_target_warnings(xhmap-ukf-sim)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_ukf_test
    SOURCES sigma_points_test.cpp stereo_models_test.cpp unscented_kalman_filter_test.cpp
    LIBRARIES xhmap_ukf xhmap_allocation_counter)

  xhmap_add_gtest(NAME xhmap_ukf_tools_test
    SOURCES filter_csv_test.cpp paper_experiment_test.cpp paper_monte_carlo_test.cpp plot_test.cpp
    LIBRARIES xhmap_ukf_command_line xhmap_ukf_plot xhmap_test_support)
  # The filter test also runs the built xhmap-ukf-filter program.
  add_dependencies(xhmap_ukf_tools_test xhmap-ukf-filter)
  target_compile_definitions(xhmap_ukf_tools_test PRIVATE
    XHMAP_UKF_FILTER_BINARY="$<TARGET_FILE:xhmap-ukf-filter>")
endif()

# xhmap-ukf-filter against an independent UKF in plain Python (no modules
# beyond the standard library), both models and all schemes.
if(BUILD_TESTING)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME xhmap_ukf_filter_vs_python_reference
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/testing/reference_ukf.py
              $<TARGET_FILE:xhmap-ukf-filter>)
    set_tests_properties(xhmap_ukf_filter_vs_python_reference PROPERTIES
      LABELS "unit;python" TIMEOUT 120)
  endif()
endif()
