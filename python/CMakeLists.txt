# The Python module `tetrabot` (python/*.cc, pybind11), for the interpreter
# the top-level CMakeLists.txt found (Debian's /usr/bin/python3 by default):
# build/python/tetrabot.cpython-*.so, imported with PYTHONPATH=build/python.
# cmake/install.cmake installs it (component python); python/tests/ tests it.
pybind11_add_module(tetrabot_python MODULE NO_EXTRAS
  module.cc
  convert.cc
  records.cc
  specs.cc
  episodes.cc
  evolve.cc
)
set_target_properties(tetrabot_python PROPERTIES
  OUTPUT_NAME tetrabot
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(tetrabot_python PRIVATE tetrabot tetrabot_warnings)
# the static library's symbols stay inside the module (no clash with another
# extension that links ODE, yaml-cpp or TBB itself)
target_link_options(tetrabot_python PRIVATE -Wl,--exclude-libs,ALL)
