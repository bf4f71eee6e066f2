# PNG pictures for people of the plain grid and XH-map data: what clients
# and the obstacle core's tools draw. OpenCV and the grid data only.
xhmap_add_library(NAME xhmap_pictures
  SOURCES disc_map.cpp drawing.cpp pictures.cpp snapshots.cpp
  PUBLIC xhmap_grid OpenCV::core
  PRIVATE OpenCV::imgproc OpenCV::imgcodecs)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_pictures_test
    SOURCES disc_map_test.cpp pictures_test.cpp
    LIBRARIES xhmap_pictures OpenCV::imgcodecs)
endif()
