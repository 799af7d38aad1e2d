# `controller.type: python` (docs/python.md). stride_pyctl: the registry entry, which loads the
# plug-in with dlopen when a scenario names a Python controller. stride_python_controller: the
# plug-in, the only code that touches the interpreter. Neither links libpython: the stride tool
# loads it at that moment (STRIDE_LIBPYTHON), a Python process already has it.
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

add_library(stride_python_controller MODULE python_controller.cpp)
target_include_directories(stride_python_controller PRIVATE ${STRIDE_SRC})
target_link_libraries(stride_python_controller PRIVATE pybind11::headers Python3::Module)
set_target_properties(stride_python_controller PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX ""
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

add_library(stride_pyctl STATIC register_controller.cpp)
target_link_libraries(stride_pyctl PUBLIC stride_registry stride_config PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(stride_pyctl PRIVATE
  STRIDE_PYCTL_PLUGIN="$<TARGET_FILE:stride_python_controller>"
  STRIDE_LIBPYTHON="libpython${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}.so.1.0"
  STRIDE_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")
add_dependencies(stride_pyctl stride_python_controller)
