# PNG pictures for people of the plain grid and XH-map data: what clients
# and the obstacle core's tools draw. OpenCV and the grid data only.
add_library(xhmap_pictures STATIC drawing.cpp pictures.cpp)
target_include_directories(xhmap_pictures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xhmap_pictures
  PUBLIC xhmap_grid OpenCV::core PRIVATE OpenCV::imgproc OpenCV::imgcodecs)
xhmap_target_warnings(xhmap_pictures)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_pictures_test
    SOURCES pictures_test.cpp
    LIBRARIES xhmap_pictures OpenCV::imgcodecs)
endif()
