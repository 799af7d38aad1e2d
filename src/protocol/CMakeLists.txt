# stride_protocol: the Pi <-> Arduino wire protocol (header-only). The *.h headers are freestanding
# C++11 shared with firmware/; host_convert.hpp (C++20) adds the stride::JointCommand glue and
# needs stride_core, which only host targets link.
add_library(stride_protocol INTERFACE)
target_include_directories(stride_protocol INTERFACE ${STRIDE_SRC})
