# The Python module `stride` (docs/python.md): the compiled part `stride._stride` (pybind11, from
# Debian's pybind11-dev) and the pure-Python package around it, put together in
# <build>/python/stride so that `PYTHONPATH=build/release/python /usr/bin/python3 -c "import stride"`
# works after the build.
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(STRIDE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/stride)
pybind11_add_module(stride_python MODULE stride_module.cpp)
set_target_properties(stride_python PROPERTIES OUTPUT_NAME _stride
                      LIBRARY_OUTPUT_DIRECTORY ${STRIDE_PYTHON_DIR})
target_include_directories(stride_python PRIVATE ${STRIDE_SRC})
target_link_libraries(stride_python PRIVATE stride_learn stride_policy stride_builtin stride_render stride_log stride_msg)

file(GLOB STRIDE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stride/*.py)
set(STRIDE_PY_COPIES)
foreach(src ${STRIDE_PY_SOURCES})
  get_filename_component(fname ${src} NAME)
  add_custom_command(OUTPUT ${STRIDE_PYTHON_DIR}/${fname}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${STRIDE_PYTHON_DIR}/${fname}
                     DEPENDS ${src} COMMENT "python/stride/${fname}")
  list(APPEND STRIDE_PY_COPIES ${STRIDE_PYTHON_DIR}/${fname})
endforeach()
add_custom_target(stride_python_package ALL DEPENDS ${STRIDE_PY_COPIES})
add_dependencies(stride_python stride_python_package)
