# MCAP files as rosbag2's MCAP storage writes them: records, chunks with
# zstd or lz4 (Debian's libzstd and liblz4), the writer and the reader. Pure: std and the
# compression libraries only, no DDS and no generated message types.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

xhmap_add_library(NAME xhmap_mcap
  SOURCES crc32.cpp mcap_records.cpp chunk_compression.cpp output_file.cpp mcap_writer.cpp
          mcap_reader.cpp recording_playback.cpp
  PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)

if(BUILD_TESTING)
  xhmap_add_gtest(NAME xhmap_mcap_test SOURCES mcap_writer_test.cpp LIBRARIES xhmap_mcap)
  xhmap_add_gtest(NAME xhmap_mcap_reader_test SOURCES mcap_reader_test.cpp
                  LIBRARIES xhmap_mcap xhmap_test_support)
  xhmap_add_gtest(NAME xhmap_recording_playback_test SOURCES recording_playback_test.cpp
                  LIBRARIES xhmap_mcap xhmap_test_support)
endif()
