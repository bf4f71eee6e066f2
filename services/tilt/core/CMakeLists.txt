# Tilt estimation core: roll and pitch from accelerometer readings or angle
# logs, mounting rotation, low-pass filtering with variances, and the
# sources (simulated, CSV replay, Linux IIO). Eigen and std only.
xhmap_add_library(NAME xhmap_tilt
  SOURCES
    csv_source.cpp
    iio_source.cpp
    low_pass_filter.cpp
    accel_tilt.cpp
    simulated_source.cpp
    source_factory.cpp
    tilt_estimator.cpp
    tilt_sample.cpp
  PUBLIC xhmap_geometry xhmap_mcap Eigen3::Eigen
  PRIVATE xhmap_text)

# Typed tilt options from the YAML dictionary.
xhmap_add_library(NAME xhmap_tilt_options SOURCES tilt_options.cpp PUBLIC xhmap_tilt xhmap_config)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_tilt_test
    SOURCES
      csv_source_test.cpp
      iio_source_test.cpp
      low_pass_filter_test.cpp
      accel_tilt_test.cpp
      simulated_source_test.cpp
      source_factory_test.cpp
      tilt_estimator_test.cpp
    LIBRARIES xhmap_tilt xhmap_test_support)
  xhmap_add_gtest(NAME xhmap_tilt_options_test
    SOURCES tilt_options_test.cpp
    LIBRARIES xhmap_tilt_options xhmap_test_support)
  target_compile_definitions(xhmap_tilt_options_test PRIVATE
    XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}")
endif()
