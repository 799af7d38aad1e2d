# stride_log: the MCAP writer/reader and McapLog (every topic of every cycle in log.mcap).
add_library(stride_log STATIC crc32.cpp mcap_writer.cpp mcap_reader.cpp mcap_log.cpp mcap_flatten.cpp)
find_package(ZLIB REQUIRED)
# Chunk compression (log.mcap.compression: zstd); Debian's libzstd-dev ships a CMake config.
find_package(zstd CONFIG REQUIRED)
target_link_libraries(stride_log PUBLIC stride_core stride_msg PRIVATE ZLIB::ZLIB zstd::libzstd_shared)
