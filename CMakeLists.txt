cmake_minimum_required(VERSION 3.22)
project(tetrabot VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Tetrabot: simulation and evolution of resonance-driven locomotion")

option(TETRABOT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TETRABOT_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(TETRABOT_WERROR "Treat warnings as errors" OFF)
option(TETRABOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TETRABOT_MPI "Distributed evaluation over MPI (where an MPI is found)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
# pagmo2's optimisers (src/optimise/pagmo/): Debian's libpagmo-dev
find_package(pagmo 2.18 REQUIRED)
if(TETRABOT_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: building without --mpi")
    set(TETRABOT_MPI OFF)
  endif()
endif()

add_library(tetrabot_warnings INTERFACE)
target_compile_options(tetrabot_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${TETRABOT_WERROR}>:-Werror>)
# GCC 12 warns -Wrestrict inside std::string for "literal" + std::string at -O3
# (a false positive: GCC bugs 105329, 105651, fixed in 13)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(tetrabot_warnings INTERFACE -Wno-restrict)
endif()
# Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment and
# frees through its own aligned allocator, while Debian's libpagmo (built
# without it) allocated its CMA-ES and xNES vectors with plain malloc: a
# pagmo object destroyed in our code would free them the wrong way. glibc's
# and ASan's malloc both return 16-byte aligned blocks, so the sanitised
# builds keep Eigen's usual setting, libpagmo's.
set(_tetrabot_eigen_as_libpagmo EIGEN_MALLOC_ALREADY_ALIGNED=1)
if(TETRABOT_SANITIZE)
  target_compile_options(tetrabot_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tetrabot_warnings INTERFACE -fsanitize=address,undefined)
  add_compile_definitions(${_tetrabot_eigen_as_libpagmo})
endif()
# libFuzzer harnesses of the file readers (fuzz/, run by scripts/fuzz): clang
# only; everything is built instrumented for the fuzzer (its coverage) with
# AddressSanitizer + UndefinedBehaviorSanitizer, the harnesses link libFuzzer
option(TETRABOT_FUZZ "Build the libFuzzer harnesses of the file readers (clang)" OFF)
if(TETRABOT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TETRABOT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_compile_definitions(${_tetrabot_eigen_as_libpagmo})
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- scenarios/ embedded into the library: one source for CLI, tests, benchmarks
file(GLOB TETRABOT_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*)
list(JOIN TETRABOT_SCENARIO_FILES "|" TETRABOT_SCENARIO_ARG)
set(TETRABOT_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scenarios.cc)
add_custom_command(
  OUTPUT ${TETRABOT_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${TETRABOT_EMBEDDED} "-DFILES=${TETRABOT_SCENARIO_ARG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${TETRABOT_SCENARIO_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding scenarios/" VERBATIM)

# ---- the source commit, for the provenance of experiment results
set(TETRABOT_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cc)
add_custom_target(tetrabot_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${TETRABOT_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${TETRABOT_BUILD_INFO}
  COMMENT "Recording the source commit" VERBATIM)

add_library(tetrabot
  ${TETRABOT_BUILD_INFO}
  src/common/parallel.cc
  src/common/statistics.cc
  src/io/escape.cc
  src/io/files.cc
  src/io/record.cc
  src/records/episode.cc
  src/records/analysis.cc
  src/records/experiments.cc
  src/records/run.cc
  src/records/robustness.cc
  src/scenarios/scenarios.cc
  ${TETRABOT_EMBEDDED}
  src/model/spec.cc
  src/model/spec_yaml.cc
  src/model/compile.cc
  src/control/controller.cc
  src/control/controller_io.cc
  src/sim/episode.cc
  src/sim/engine.cc
  src/sim/power.cc
  src/sim/episode_inputs.cc
  src/sim/ode/ode_engine.cc
  src/formats/trajectory.cc
  src/formats/replay.cc
  src/firmware/export.cc
  src/robust/conditions.cc
  src/robust/robustness.cc
  src/optimise/config.cc
  src/optimise/problem.cc
  src/optimise/evaluator.cc
  src/optimise/operators.cc
  src/optimise/ga.cc
  src/optimise/hill_climber.cc
  src/optimise/registry.cc
  src/optimise/pagmo/adapter.cc
  src/optimise/pagmo/algorithms.cc
  src/optimise/run.cc
  src/optimise/run_files.cc
  src/analysis/spectrum.cc
  src/analysis/modes.cc
  src/analysis/directions.cc
  src/analysis/firmware.cc
  src/steer/steer.cc
  src/analysis/rolling.cc
  src/analysis/resonance.cc
  src/analysis/power.cc
  src/analysis/engines.cc
  src/analysis/gait.cc
  src/io/svg.cc
  src/experiment/spec.cc
  src/experiment/run.cc
  src/experiment/evolutions.cc
  src/experiment/optimisers.cc
  src/experiment/optimisers_library.cc
  src/experiment/gaits.cc
  src/experiment/surfaces.cc
  src/experiment/robot.cc
  src/experiment/engines.cc
  src/experiment/robust.cc
  src/experiment/steering.cc
)
# ---- the native engine: its kernel is compiled without floating-point
# contraction (no fused multiply-add), so that a SIMD lane gives exactly a
# scalar episode's bits; the batch loop is built once portable and, on
# x86-64, once each for AVX2 and AVX-512, chosen at run time
# (src/sim/native/dispatch.cc)
option(TETRABOT_NATIVE_ARCH "Build the native engine for this host's instruction set (-march=native)" OFF)
# (TETRABOT_NATIVE_ARCH builds the batch loops for this host: only they,
# which include no Eigen, whose types' alignment would otherwise differ
# between files built for different instruction sets)
set(_native_flags -ffp-contract=off -Wno-psabi)
target_sources(tetrabot PRIVATE src/sim/native/native_engine.cc src/sim/native/dispatch.cc)
set_source_files_properties(src/sim/native/native_engine.cc PROPERTIES COMPILE_OPTIONS "${_native_flags}")
if(TETRABOT_NATIVE_ARCH)
  list(APPEND _native_flags -march=native)
endif()
add_library(tetrabot_native_portable OBJECT src/sim/native/batch.cc)
target_compile_definitions(tetrabot_native_portable PRIVATE TETRABOT_NATIVE_ISA=portable)
target_compile_options(tetrabot_native_portable PRIVATE ${_native_flags})
set(_native_objects tetrabot_native_portable)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  foreach(_isa avx2 avx512)
    add_library(tetrabot_native_${_isa} OBJECT src/sim/native/batch.cc)
    target_compile_definitions(tetrabot_native_${_isa} PRIVATE TETRABOT_NATIVE_ISA=${_isa})
    list(APPEND _native_objects tetrabot_native_${_isa})
  endforeach()
  target_compile_options(tetrabot_native_avx2 PRIVATE ${_native_flags} -mavx2)
  target_compile_options(tetrabot_native_avx512 PRIVATE ${_native_flags} -mavx512f)
  target_compile_definitions(tetrabot PRIVATE TETRABOT_NATIVE_X86)
endif()
foreach(_o IN LISTS _native_objects)
  set_target_properties(${_o} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(${_o} PRIVATE tetrabot_warnings)
  target_sources(tetrabot PRIVATE $<TARGET_OBJECTS:${_o}>)
endforeach()
add_dependencies(tetrabot tetrabot_build_info)
# position-independent, so that the library links into a shared object too
# (the Python module, python/; other projects' shared libraries)
set_target_properties(tetrabot PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(tetrabot::tetrabot ALIAS tetrabot)
if(TETRABOT_MPI)
  target_sources(tetrabot PRIVATE src/optimise/mpi_evaluator.cc)
  target_link_libraries(tetrabot PRIVATE MPI::MPI_CXX)
  target_compile_definitions(tetrabot PUBLIC TETRABOT_HAVE_MPI)
endif()
# ---- MuJoCo, the second engine: optional at build time (Debian's
# libmujoco-dev, which scripts/setup installs); without it --engine mujoco
# says how to get it
option(TETRABOT_MUJOCO "The MuJoCo engine (where libmujoco-dev is found)" ON)
if(TETRABOT_MUJOCO)
  find_package(mujoco 2.2 QUIET)
  if(NOT mujoco_FOUND)
    message(STATUS "MuJoCo not found: building without --engine mujoco")
    set(TETRABOT_MUJOCO OFF)
  else()
    # Debian's mujocoTargets.cmake names /usr/include/libqhull_r/, which only
    # libqhull-dev provides (libmujoco-dev does not depend on it) and MuJoCo's
    # public headers never include: drop include paths that do not exist
    get_target_property(_mujoco_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    set(_mujoco_kept)
    foreach(_dir IN LISTS _mujoco_inc)
      if(EXISTS "${_dir}")
        list(APPEND _mujoco_kept "${_dir}")
      endif()
    endforeach()
    set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_kept}")
  endif()
endif()
if(TETRABOT_MUJOCO)
  target_sources(tetrabot PRIVATE src/sim/mujoco/mujoco_engine.cc)
  target_link_libraries(tetrabot PRIVATE mujoco::mujoco)
  target_compile_definitions(tetrabot PUBLIC TETRABOT_HAVE_MUJOCO)
endif()
target_include_directories(tetrabot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# (the warnings are this build's own: an installed library's consumer gets none)
target_link_libraries(tetrabot
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:tetrabot_warnings> PkgConfig::ODE yaml-cpp TBB::tbb Pagmo::pagmo)

# ---- the 3D viewer (web/): npm packages installed from the lock file into this
# build directory (never into the source tree, so two build directories do not
# race), bundled by esbuild into one script, embedded into tetrabot_viewer.
# Only tetrabot_viewer and what links it (the CLI) need npm.
find_program(TETRABOT_NPM npm)
find_program(TETRABOT_NODE node)
if(NOT TETRABOT_NPM OR NOT TETRABOT_NODE)
  message(FATAL_ERROR "node and npm not found: run scripts/setup (Debian packages nodejs npm)")
endif()
set(TETRABOT_WEB_BUILD ${CMAKE_CURRENT_BINARY_DIR}/web)
set(TETRABOT_WEB_MODULES ${TETRABOT_WEB_BUILD}/node_modules)
file(MAKE_DIRECTORY ${TETRABOT_WEB_BUILD})
set(TETRABOT_NPM_STAMP ${TETRABOT_WEB_BUILD}/npm-ci.stamp)
add_custom_command(
  OUTPUT ${TETRABOT_NPM_STAMP}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json ${TETRABOT_WEB_BUILD}
  COMMAND ${TETRABOT_NPM} ci --ignore-scripts --prefer-offline --no-audit --no-fund
          --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${TETRABOT_NPM_STAMP}
  WORKING_DIRECTORY ${TETRABOT_WEB_BUILD}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
  COMMENT "Installing the viewer's npm packages (web/package-lock.json)" VERBATIM)
file(GLOB TETRABOT_VIEWER_JS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*.js)
set(TETRABOT_VIEWER_BUNDLE ${TETRABOT_WEB_BUILD}/viewer.bundle.js)
add_custom_command(
  OUTPUT ${TETRABOT_VIEWER_BUNDLE}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${TETRABOT_WEB_MODULES} ${TETRABOT_NODE}
          ${TETRABOT_WEB_MODULES}/esbuild/bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/web/src/main.js
          --bundle --format=iife --minify --target=es2020 --legal-comments=eof
          --log-level=warning --outfile=${TETRABOT_VIEWER_BUNDLE}
  DEPENDS ${TETRABOT_VIEWER_JS} ${TETRABOT_NPM_STAMP}
  COMMENT "Bundling the viewer (web/src, three.js)" VERBATIM)
set(TETRABOT_VIEWER_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_bundle.cc)
add_custom_command(
  OUTPUT ${TETRABOT_VIEWER_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DIN=${TETRABOT_VIEWER_BUNDLE} -DOUT=${TETRABOT_VIEWER_EMBEDDED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
  DEPENDS ${TETRABOT_VIEWER_BUNDLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
  COMMENT "Embedding the viewer bundle" VERBATIM)
add_library(tetrabot_viewer STATIC src/viewer/viewer.cc src/viewer/video.cc
            ${TETRABOT_VIEWER_EMBEDDED})
target_link_libraries(tetrabot_viewer PUBLIC tetrabot PRIVATE $<BUILD_INTERFACE:tetrabot_warnings>)
add_library(tetrabot::viewer ALIAS tetrabot_viewer)

# tetrabot report: reads run and experiment directories, writes pages (with
# the viewer, so it links tetrabot_viewer)
add_library(tetrabot_report STATIC
  src/report/report.cc
  src/report/robustness_figures.cc
  src/report/document.cc
  src/report/claims.cc
  src/report/experiment_report.cc
  src/report/run_report.cc
)
target_link_libraries(tetrabot_report PUBLIC tetrabot tetrabot_viewer
                      PRIVATE $<BUILD_INTERFACE:tetrabot_warnings>)
add_library(tetrabot::report ALIAS tetrabot_report)

add_executable(tetrabot_cli
  apps/tetrabot/main.cc
  apps/tetrabot/simulate.cc
  apps/tetrabot/robot.cc
  apps/tetrabot/evolve.cc
  apps/tetrabot/analyze.cc
  apps/tetrabot/analyze_rolling.cc
  apps/tetrabot/analyze_firmware.cc
  apps/tetrabot/analyze_resonance.cc
  apps/tetrabot/analyze_power.cc
  apps/tetrabot/analyze_engines.cc
  apps/tetrabot/view.cc
  apps/tetrabot/experiment.cc
  apps/tetrabot/report.cc
  apps/tetrabot/robustness.cc
  apps/tetrabot/export.cc
  apps/tetrabot/steer.cc
)
set_target_properties(tetrabot_cli PROPERTIES OUTPUT_NAME tetrabot)
target_link_libraries(tetrabot_cli PRIVATE tetrabot tetrabot_viewer tetrabot_report tetrabot_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)

# ---- the Python module (python/, issue 18): optional at build time (Debian's
# pybind11-dev, python3-dev and python3-numpy, which scripts/setup installs),
# built for Debian's /usr/bin/python3 where it exists (-DPython3_EXECUTABLE=
# picks another)
option(TETRABOT_PYTHON "The Python module (where pybind11 and Python 3.11 with NumPy are found)" ON)
if(TETRABOT_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 3.11 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.10 CONFIG)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "Python 3.11 with NumPy, or pybind11, not found: building without the Python module")
    set(TETRABOT_PYTHON OFF)
  else()
    message(STATUS "The Python module for ${Python3_EXECUTABLE} ${Python3_VERSION}, NumPy ${Python3_NumPy_VERSION}")
    add_subdirectory(python)
  endif()
endif()

# ---- cmake --install, find_package(tetrabot), cpack -G DEB
include(cmake/install.cmake)

if(TETRABOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TETRABOT_PYTHON)
    add_subdirectory(python/tests)
  endif()
endif()
if(TETRABOT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TETRABOT_FUZZ)
  add_subdirectory(fuzz)
endif()
