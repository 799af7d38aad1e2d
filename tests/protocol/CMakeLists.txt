stride_add_test(protocol_test
  SOURCES crc_cobs_test.cpp decoder_test.cpp convert_test.cpp
  LIBS stride_protocol stride_core stride_servo)

# The protocol headers are also firmware source: prove they build as freestanding C++11 with no
# C++ standard library headers and no float->double promotion (as tests/servo does).
add_library(protocol_freestanding_check OBJECT freestanding_compile_test.cpp)
target_link_libraries(protocol_freestanding_check PRIVATE stride_protocol)
set_target_properties(protocol_freestanding_check PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF)
target_compile_options(protocol_freestanding_check PRIVATE
  -nostdinc++ -ffreestanding -fno-exceptions -fno-rtti -Wall -Wextra -Wconversion
  -Wdouble-promotion -Werror)

# And, where avr-gcc is installed (Debian: gcc-avr avr-libc), with the firmware's own compiler;
# the second test links a minimal decoder + encoder program and prints its flash/RAM use.
find_program(STRIDE_AVR_GXX avr-g++)
find_program(STRIDE_AVR_SIZE avr-size)
if(STRIDE_AVR_GXX)
  set(STRIDE_PROTOCOL_AVR_FLAGS -mmcu=atmega2560 -std=gnu++11 -Os -fno-exceptions -fno-rtti
      -Wall -Wextra -Wconversion -Wdouble-promotion -Werror -I${STRIDE_SRC})
  add_test(NAME protocol_avr_compile
    COMMAND ${STRIDE_AVR_GXX} ${STRIDE_PROTOCOL_AVR_FLAGS}
            -c ${CMAKE_CURRENT_SOURCE_DIR}/freestanding_compile_test.cpp
            -o ${CMAKE_CURRENT_BINARY_DIR}/protocol_avr_check.o)
  if(STRIDE_AVR_SIZE)
    add_test(NAME protocol_avr_size
      COMMAND sh -c "\"$0\" \"$@\" && \"${STRIDE_AVR_SIZE}\" -C --mcu=atmega2560 \
${CMAKE_CURRENT_BINARY_DIR}/protocol_avr_size.elf"
              ${STRIDE_AVR_GXX} ${STRIDE_PROTOCOL_AVR_FLAGS} -Wl,--gc-sections -ffunction-sections
              ${CMAKE_CURRENT_SOURCE_DIR}/avr_size_main.cpp
              -o ${CMAKE_CURRENT_BINARY_DIR}/protocol_avr_size.elf)
  endif()
endif()

# libFuzzer target for the decoder. It needs clang++ with the fuzzer runtime (Debian: clang,
# libclang-rt-14-dev), which is usually not the project's compiler, so it is built by a custom
# command with that clang++ (probed at configure time) rather than as a normal target.
find_program(STRIDE_FUZZ_CXX NAMES clang++ clang++-14)
if(STRIDE_FUZZ_CXX AND NOT DEFINED STRIDE_FUZZ_WORKS)
  set(_probe ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.cpp)
  file(WRITE ${_probe} "#include <cstddef>\n#include <cstdint>\nextern \"C\" int "
       "LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(
    COMMAND ${STRIDE_FUZZ_CXX} -std=c++20 -fsanitize=fuzzer,address,undefined ${_probe}
            -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe
    RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(_probe_rc EQUAL 0)
    set(STRIDE_FUZZ_WORKS ON CACHE INTERNAL "clang++ links -fsanitize=fuzzer")
  else()
    set(STRIDE_FUZZ_WORKS OFF CACHE INTERNAL "clang++ links -fsanitize=fuzzer")
  endif()
endif()
if(STRIDE_FUZZ_WORKS)
  message(STATUS "protocol fuzzer: ${STRIDE_FUZZ_CXX} with -fsanitize=fuzzer")
  file(GLOB _protocol_headers CONFIGURE_DEPENDS ${STRIDE_SRC}/protocol/*.h)
  set(_fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/protocol_fuzz_decoder)
  add_custom_command(
    OUTPUT ${_fuzz_bin}
    COMMAND ${STRIDE_FUZZ_CXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=all -I${STRIDE_SRC}
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_decoder.cpp -o ${_fuzz_bin}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_decoder.cpp ${_protocol_headers}
    COMMENT "Building the protocol decoder fuzzer (libFuzzer)")
  add_custom_target(protocol_fuzz_decoder_bin ALL DEPENDS ${_fuzz_bin})
  # Bounded run for CI: at most 20 s (or 3M inputs) on one core; a fresh corpus each run.
  add_test(NAME protocol_fuzz_decoder
    COMMAND ${_fuzz_bin} -max_total_time=20 -runs=3000000 -max_len=4096 -seed=1
            -print_final_stats=1)
  set_tests_properties(protocol_fuzz_decoder PROPERTIES TIMEOUT 60)
else()
  message(STATUS "protocol fuzzer: skipped (no clang++ with -fsanitize=fuzzer)")
endif()
