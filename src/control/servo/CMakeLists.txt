# stride_servo: freestanding joint servo, DC motor model and velocity estimator (header-only).
# The same headers are compiled by avr-gcc for the Arduino firmware, so they stay C++11-clean.
add_library(stride_servo INTERFACE)
target_include_directories(stride_servo INTERFACE ${STRIDE_SRC})
