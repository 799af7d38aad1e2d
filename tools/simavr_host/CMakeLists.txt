# stride_simavr_host and the stride_simavr library (SimBoard) that the firmware-in-the-loop tests
# link: the real firmware ELFs in simavr with UART0 on a pty. Needs Debian's libsimavr-dev and
# libelf-dev (scripts/deps.txt); skipped with a notice when they are missing.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(STRIDE_SIMAVR QUIET IMPORTED_TARGET simavr libelf)
endif()
if(NOT STRIDE_SIMAVR_FOUND)
  message(STATUS "simavr host: libsimavr-dev / libelf-dev not found, stride_simavr_host skipped")
  return()
endif()
set(STRIDE_HAVE_SIMAVR ON CACHE INTERNAL "libsimavr found")

add_library(stride_simavr STATIC sim_board.cpp)
target_include_directories(stride_simavr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stride_simavr PUBLIC PkgConfig::STRIDE_SIMAVR)
# simavr's C headers use GNU extensions (zero-length arrays, anonymous unions in structs).
target_compile_options(stride_simavr PRIVATE -Wno-pedantic)

add_executable(stride_simavr_host main.cpp)
target_link_libraries(stride_simavr_host PRIVATE stride_simavr)
