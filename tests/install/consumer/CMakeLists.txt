# A project of someone else's that uses an installed Tetrabot
# (tests/install/install_test.sh configures it with CMAKE_PREFIX_PATH=PREFIX):
#   consumer          one episode through the public API (main.cc)
#   consumer_headers  every installed header alone in a file of its own, twice
#                     (it needs nothing but itself and what the package gives)
cmake_minimum_required(VERSION 3.22)
project(tetrabot_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tetrabot 0.1 REQUIRED)
message(STATUS "tetrabot ${tetrabot_VERSION} from ${tetrabot_DIR}: MPI ${tetrabot_HAVE_MPI}, "
               "MuJoCo ${tetrabot_HAVE_MUJOCO}")

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE tetrabot::tetrabot)
target_compile_definitions(consumer PRIVATE
  CONFIG_HAS_MUJOCO=$<IF:$<BOOL:${tetrabot_HAVE_MUJOCO}>,true,false>)

option(CONSUMER_HEADERS "Compile every installed header on its own" ON)
if(CONSUMER_HEADERS)
  get_target_property(_include tetrabot::tetrabot INTERFACE_INCLUDE_DIRECTORIES)
  list(GET _include 0 _include)
  file(GLOB_RECURSE _headers RELATIVE ${_include} ${_include}/tetrabot/*.h)
  if(NOT _headers)
    message(FATAL_ERROR "no headers under ${_include}/tetrabot")
  endif()
  set(_sources)
  foreach(_h IN LISTS _headers)
    string(MAKE_C_IDENTIFIER ${_h} _name)
    set(_cc ${CMAKE_CURRENT_BINARY_DIR}/headers/${_name}.cc)
    file(CONFIGURE OUTPUT ${_cc} CONTENT "#include \"${_h}\"\n#include \"${_h}\"\n")
    list(APPEND _sources ${_cc})
  endforeach()
  list(LENGTH _headers _count)
  message(STATUS "${_count} installed headers, each compiled alone")
  add_library(consumer_headers OBJECT ${_sources})
  # (tetrabot::report links tetrabot::viewer and tetrabot::tetrabot: every header's include path)
  target_link_libraries(consumer_headers PRIVATE tetrabot::report)
  # (compiled, never linked nor run: no time spent optimising)
  target_compile_options(consumer_headers PRIVATE -O0)
endif()
