# `cmake --install build --prefix P` and `cpack -G DEB` (included by the top
# CMakeLists.txt once every target exists). What goes where, in components:
#   cli     P/bin/tetrabot                                 -> package tetrabot
#   dev     P/lib/libtetrabot{,_viewer,_report}.a,
#           P/include/tetrabot/**.h,
#           P/lib/cmake/tetrabot/ (find_package(tetrabot)) -> package libtetrabot-dev
#   python  P/lib/python3/dist-packages/tetrabot.cpython-*.so (Debian's
#           interpreter; TETRABOT_PYTHON_INSTALL_DIR)   -> package python3-tetrabot
# tests/install/install_test.sh installs the build into a temporary prefix,
# builds tests/install/consumer against it and checks both packages.
include(CMakePackageConfigHelpers)

set(TETRABOT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tetrabot)

install(TARGETS tetrabot_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)

# the libraries under the names consumers use: tetrabot::tetrabot, and for
# the pages tetrabot::viewer and tetrabot::report (their headers are among
# include/tetrabot/, so their code is installed too)
set_target_properties(tetrabot_viewer PROPERTIES EXPORT_NAME viewer)
set_target_properties(tetrabot_report PROPERTIES EXPORT_NAME report)
install(TARGETS tetrabot tetrabot_viewer tetrabot_report EXPORT tetrabotTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY include/tetrabot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.h")
install(EXPORT tetrabotTargets NAMESPACE tetrabot:: DESTINATION ${TETRABOT_CMAKE_DIR}
        COMPONENT dev)
# the config finds the libraries' link dependencies again (a static library's
# consumer links them) and records which optional parts were built in
configure_package_config_file(cmake/tetrabotConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tetrabotConfig.cmake INSTALL_DESTINATION ${TETRABOT_CMAKE_DIR})
# (0.x: a new minor version may change the interface)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tetrabotConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tetrabotConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tetrabotConfigVersion.cmake
        DESTINATION ${TETRABOT_CMAKE_DIR} COMPONENT dev)

# ---- the Python module (python/), into the prefix's Python site directory:
# relative to the prefix, so that --prefix P puts it under P. For Debian's
# interpreter its place for packages (scheme deb_system:
# lib/python3/dist-packages, on Debian's sys.path under /usr, where the
# package python3-tetrabot puts it); for another, its own platlib
# (lib/python3.X/site-packages). tests/install/install_test.sh imports it
# from P.
if(TARGET tetrabot_python)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sysconfig; s = 'deb_system' if 'deb_system' in sysconfig.get_scheme_names() else 'posix_prefix'; print(sysconfig.get_path('platlib', s, vars={'base': '', 'platbase': ''}).lstrip('/'))"
    OUTPUT_VARIABLE _python_dir OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(TETRABOT_PYTHON_INSTALL_DIR "${_python_dir}" CACHE STRING
      "The Python module's directory, relative to the install prefix")
  install(TARGETS tetrabot_python LIBRARY DESTINATION ${TETRABOT_PYTHON_INSTALL_DIR}
          COMPONENT python)
endif()

# ---- the Debian packages (cpack -G DEB), one per component: the CLI needs
# the shared libraries it links, the development files need the -dev
# packages that find_package(tetrabot) finds (headers, .so links, CMake and
# pkg-config files), which a user of the CLI alone should not have to install
set(CPACK_PACKAGE_NAME tetrabot)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "Tetrabot maintainers <maintainers@users.noreply.tetrabot.example>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL cli dev)
if(TARGET tetrabot_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_CLI_PACKAGE_NAME tetrabot)
set(CPACK_DEBIAN_CLI_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libtetrabot-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-tetrabot)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_COMPONENT_CLI_DESCRIPTION
    "${PROJECT_DESCRIPTION}\nThe command-line tool: tetrabot simulate, evolve, analyze, view, experiment, report, robustness.")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "${PROJECT_DESCRIPTION}\nThe C++ library (static), its headers and its CMake package: find_package(tetrabot) gives tetrabot::tetrabot.")
# The CLI's Depends: dpkg-shlibdeps (dpkg-dev) reads the shared libraries
# bin/tetrabot links and names the Debian packages that hold them, with the
# versions its symbols need: exact for this build (MPI, MuJoCo in or out),
# where a hand-written list would drift from what is linked.
set(CPACK_DEBIAN_CLI_PACKAGE_SHLIBDEPS ON)
# The Python module's: the same for the libraries it links, and the
# interpreter it was built for (its ABI: this minor version) with NumPy,
# which it imports
if(TARGET tetrabot_python)
  set(CPACK_COMPONENT_PYTHON_DESCRIPTION
      "${PROJECT_DESCRIPTION}\nThe Python module tetrabot: specs, simulate, evaluate_batch, evolve.")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
  math(EXPR _python_next "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${_python_next}), python3-numpy")
endif()
# The development files' Depends: the Debian package holding each file that
# find_package(tetrabot) uses again (tetrabotConfig.cmake.in), asked of dpkg
# for the files this configure found (none where dpkg is absent).
set(_tetrabot_dev_files ${Eigen3_CONFIG} ${nlohmann_json_CONFIG} ${yaml-cpp_CONFIG}
    ${TBB_CONFIG} ${pagmo_CONFIG} ${ODE_LINK_LIBRARIES})
if(TETRABOT_MPI)
  list(APPEND _tetrabot_dev_files ${MPI_CXX_HEADER_DIR}/mpi.h)
endif()
if(TETRABOT_MUJOCO)
  list(APPEND _tetrabot_dev_files ${mujoco_CONFIG})
endif()
find_program(TETRABOT_DPKG_QUERY dpkg-query)
# (tetrabotConfig.cmake runs pkg-config for ODE: pkgconf, or its old name)
set(_tetrabot_dev_depends "pkgconf | pkg-config")
if(TETRABOT_DPKG_QUERY)
  foreach(_file IN LISTS _tetrabot_dev_files)
    file(REAL_PATH "${_file}" _real)
    execute_process(COMMAND ${TETRABOT_DPKG_QUERY} -S "${_file}" OUTPUT_VARIABLE _owner
                    RESULT_VARIABLE _rc ERROR_QUIET)
    if(NOT _rc EQUAL 0)
      execute_process(COMMAND ${TETRABOT_DPKG_QUERY} -S "${_real}" OUTPUT_VARIABLE _owner
                      RESULT_VARIABLE _rc ERROR_QUIET)
    endif()
    if(_rc EQUAL 0 AND _owner MATCHES "^([^:, ]+)")
      list(APPEND _tetrabot_dev_depends ${CMAKE_MATCH_1})
    else()
      message(WARNING "No Debian package holds ${_file}: libtetrabot-dev will not depend on it")
    endif()
  endforeach()
else()
  message(STATUS "dpkg-query not found: libtetrabot-dev names no -dev packages it depends on")
endif()
list(REMOVE_DUPLICATES _tetrabot_dev_depends)
list(JOIN _tetrabot_dev_depends ", " CPACK_DEBIAN_DEV_PACKAGE_DEPENDS)
message(STATUS "libtetrabot-dev depends on ${CPACK_DEBIAN_DEV_PACKAGE_DEPENDS}")
include(CPack)
