stride_add_test(servo_test
  SOURCES motor_model_test.cpp joint_servo_test.cpp velocity_estimator_test.cpp
          fixed_servo_test.cpp
  LIBS stride_servo stride_core)

# The servo headers are also firmware source: prove they build as freestanding C++11 with no C++
# standard library headers and no float->double promotion (which would make host and AVR differ).
add_library(servo_freestanding_check OBJECT freestanding_compile_test.cpp)
target_link_libraries(servo_freestanding_check PRIVATE stride_servo)
set_target_properties(servo_freestanding_check PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF)
target_compile_options(servo_freestanding_check PRIVATE
  -nostdinc++ -ffreestanding -fno-exceptions -fno-rtti -Wdouble-promotion -Wconversion -Werror)

# And, where avr-gcc is installed (Debian: gcc-avr avr-libc), with the firmware's own compiler.
find_program(STRIDE_AVR_GXX avr-g++)
if(STRIDE_AVR_GXX)
  add_test(NAME servo_avr_compile
    COMMAND ${STRIDE_AVR_GXX} -mmcu=atmega2560 -std=gnu++11 -Os -Wall -Wextra -Wdouble-promotion
            -Werror -I${STRIDE_SRC} -c ${CMAKE_CURRENT_SOURCE_DIR}/freestanding_compile_test.cpp
            -o ${CMAKE_CURRENT_BINARY_DIR}/servo_avr_check.o)
endif()
