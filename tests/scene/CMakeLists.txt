# Tests across services on synthetic scenes: frames rendered by the camera's
# scene library (exact disparity, labels and ground truth) through the
# obstacle service's XH-map pipeline.
xhmap_add_gtest(NAME xhmap_xh_scene_test
  SOURCES xh_scene_test.cpp
  LIBRARIES xhmap_xh_pictures xhmap_scene_testing
  TIMEOUT 300)
