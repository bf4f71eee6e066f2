# xhmap-foxglove: the topics to Foxglove over its WebSocket protocol and a
# self-contained browser view, on one port (Boost.Beast, header-only).
find_package(Boost 1.74 REQUIRED)

# The protocol without sockets: strict JSON, the messages, a client's
# subscriptions and bounded queue.
xhmap_add_library(NAME xhmap_foxglove_protocol
  SOURCES json_reader.cpp protocol.cpp client_state.cpp)

# The page, built into the program.
set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/page.cpp)
add_custom_command(OUTPUT ${page_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/page/index.html
          -DOUTPUT=${page_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the live view page" VERBATIM)

xhmap_add_library(NAME xhmap_foxglove_server SOURCES bridge_server.cpp ${page_cpp}
  PUBLIC xhmap_foxglove_protocol Boost::headers)
find_package(Threads REQUIRED)
target_link_libraries(xhmap_foxglove_server PUBLIC Threads::Threads)

add_executable(xhmap-foxglove foxglove_main.cpp)
target_link_libraries(xhmap-foxglove
  PRIVATE xhmap_foxglove_server xhmap_message_definitions xhmap_topic_readers
          xhmap_recorded_topics xhmap_dds xhmap_program xhmap_command_line)
xhmap_target_warnings(xhmap-foxglove)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_foxglove_protocol_test SOURCES protocol_test.cpp
                  LIBRARIES xhmap_foxglove_protocol)
endif()
