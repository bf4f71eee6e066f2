# The KITTI preset scored against LiDAR ground truth (docs/evaluation.md):
# runs xhmap-match and xhmap-evaluate; the scores need shared/data/kitti
# and skip without it.
xhmap_add_gtest(NAME xhmap_kitti_evaluation_test SOURCES kitti_evaluation_test.cpp
                LIBRARIES xhmap_test_support OpenCV::core OpenCV::imgcodecs)
add_dependencies(xhmap_kitti_evaluation_test xhmap-match xhmap-evaluate)
target_compile_definitions(xhmap_kitti_evaluation_test PRIVATE
  XHMAP_MATCH_BINARY="$<TARGET_FILE:xhmap-match>"
  XHMAP_EVALUATE_BINARY="$<TARGET_FILE:xhmap-evaluate>"
  XHMAP_CONFIG_DIR="${XHMAP_CONFIG_DIR}")
