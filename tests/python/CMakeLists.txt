# The Python module and its environments, as Python users meet them (docs/python.md): unittest
# under Debian's /usr/bin/python3 with the build tree's module on PYTHONPATH.
foreach(t test_module test_envs test_controller test_policy test_train test_docs)
  add_test(NAME python_${t}
           COMMAND /usr/bin/python3 -m unittest -v ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${t} PROPERTIES TIMEOUT 600
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;STRIDE_EXE=$<TARGET_FILE:stride>;PYTHONDONTWRITEBYTECODE=1")
endforeach()
