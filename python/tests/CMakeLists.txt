# The Python module's tests (python/tests/test_*.py), one CTest test a file,
# each run by Debian's python3-pytest with the interpreter the module was
# built for and the module from the build (PYTHONPATH); the CLI is there to
# compare with (TETRABOT_CLI), the example at tiny scale (test_example.py).
file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(_file IN LISTS _python_tests)
  get_filename_component(_name ${_file} NAME_WE)
  string(REGEX REPLACE "^test_" "python_" _name ${_name})
  add_test(NAME ${_name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_file})
  set_tests_properties(${_name} PROPERTIES
    LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:tetrabot_python>;PYTHONDONTWRITEBYTECODE=1;TETRABOT_CLI=$<TARGET_FILE:tetrabot_cli>;TETRABOT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
