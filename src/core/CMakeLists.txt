add_library(stride_core INTERFACE)
target_include_directories(stride_core INTERFACE ${STRIDE_SRC})
target_compile_features(stride_core INTERFACE cxx_std_20)
