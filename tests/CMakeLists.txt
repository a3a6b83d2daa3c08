find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(tetrabot_tests
  model/spec_test.cc
  model/compile_test.cc
  control/controller_test.cc
  control/servo_link_test.cc
  sim/servo_test.cc
  sim/spring_test.cc
  sim/episode_test.cc
  sim/determinism_test.cc
  sim/start_test.cc
  sim/mujoco_test.cc
  sim/native_test.cc
  formats/replay_test.cc
  formats/trajectory_test.cc
  firmware/export_test.cc
  optimise/operators_test.cc
  optimise/algorithm_test.cc
  optimise/run_test.cc
  optimise/config_test.cc
  optimise/verify_test.cc
  optimise/pagmo_test.cc
  analysis/modes_test.cc
  analysis/directions_test.cc
  analysis/rolling_test.cc
  analysis/resonance_test.cc
  analysis/power_test.cc
  analysis/engines_test.cc
  analysis/gait_test.cc
  common/statistics_test.cc
  io/svg_test.cc
  io/escape_test.cc
  io/json_test.cc
  io/fuzz_regression_test.cc
  ${PROJECT_SOURCE_DIR}/fuzz/readers.cc
  records/record_test.cc
  robust/conditions_test.cc
  robust/robustness_test.cc
  steer/steer_test.cc
)
target_link_libraries(tetrabot_tests PRIVATE tetrabot tetrabot_warnings GTest::gtest_main
                      Pagmo::pagmo)  # pagmo_test.cc reaches src/optimise/pagmo/adapter.h
# (the root, for fuzz/readers.h: the fuzzers' readers, which replay their findings)
target_include_directories(tetrabot_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tetrabot_tests PRIVATE TETRABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tetrabot_tests DISCOVERY_TIMEOUT 60)
# the exported firmware (firmware/export_test.cc) is compiled by the host's C
# compiler and checked with nm; where Debian's gcc-avr and arduino-core-avr
# are installed (scripts/setup installs them), also for an AVR Arduino (else
# that test fails, naming what to install)
find_program(TETRABOT_HOST_CC NAMES cc gcc clang REQUIRED)
set(_nm "${CMAKE_NM}")
if(NOT _nm)
  find_program(_nm NAMES nm REQUIRED)
endif()
target_compile_definitions(tetrabot_tests PRIVATE TETRABOT_HOST_CC="${TETRABOT_HOST_CC}"
                           TETRABOT_NM="${_nm}")
find_program(TETRABOT_AVR_GCC avr-gcc)
find_program(TETRABOT_AVR_GPP avr-g++)
set(_arduino_avr /usr/share/arduino/hardware/arduino/avr)
set(_avr_gcc "")  # empty: the AVR test fails, naming the packages
set(_avr_gpp "")
if(TETRABOT_AVR_GCC AND TETRABOT_AVR_GPP AND EXISTS ${_arduino_avr}/cores/arduino/Arduino.h)
  set(_avr_gcc "${TETRABOT_AVR_GCC}")
  set(_avr_gpp "${TETRABOT_AVR_GPP}")
endif()
target_compile_definitions(tetrabot_tests PRIVATE TETRABOT_AVR_GCC="${_avr_gcc}"
                           TETRABOT_AVR_GPP="${_avr_gpp}"
                           TETRABOT_ARDUINO_CORE="${_arduino_avr}/cores/arduino"
                           TETRABOT_ARDUINO_VARIANTS="${_arduino_avr}/variants")

# the long tests (tens of seconds each: ctest -L long runs them alone, -LE long skips them)
add_executable(tetrabot_long_tests sim/native_long_test.cc)
target_link_libraries(tetrabot_long_tests PRIVATE tetrabot tetrabot_warnings GTest::gtest_main)
gtest_discover_tests(tetrabot_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 600)

# end-to-end tests of the CLI binary (exit codes, messages, files)
add_executable(tetrabot_cli_tests apps/cli_test.cc apps/view_cli_test.cc apps/experiment_cli_test.cc
               apps/results_cli_test.cc apps/robustness_cli_test.cc apps/fault_cli_test.cc
               apps/link_cli_test.cc apps/export_cli_test.cc apps/steer_cli_test.cc)
# (the library only to read the CLI's files back typed, as their readers do)
target_link_libraries(tetrabot_cli_tests PRIVATE tetrabot tetrabot_warnings GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(tetrabot_cli_tests PRIVATE
  TETRABOT_CLI="$<TARGET_FILE:tetrabot_cli>"
  TETRABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tetrabot_cli_tests tetrabot_cli)
if(TETRABOT_MPI)
  target_compile_definitions(tetrabot_cli_tests PRIVATE TETRABOT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
if(TETRABOT_MUJOCO)
  target_compile_definitions(tetrabot_cli_tests PRIVATE TETRABOT_HAVE_MUJOCO)
endif()
gtest_discover_tests(tetrabot_cli_tests DISCOVERY_TIMEOUT 60)

# the viewer's pages (links tetrabot_viewer, so it is apart from tetrabot_tests,
# which the sanitizer build makes without npm)
add_executable(tetrabot_viewer_tests viewer/viewer_test.cc)
target_link_libraries(tetrabot_viewer_tests PRIVATE tetrabot_viewer tetrabot_warnings
                      GTest::gtest_main)
gtest_discover_tests(tetrabot_viewer_tests DISCOVERY_TIMEOUT 60)

# the viewer in a real browser: headless Debian chromium driven by
# playwright-core (installed into the build directory with the viewer's packages)
find_program(TETRABOT_CHROMIUM NAMES chromium chromium-browser)
add_test(NAME viewer_browser
         COMMAND ${TETRABOT_NODE} ${PROJECT_SOURCE_DIR}/tests/web/viewer_test.mjs
                 --build ${PROJECT_BINARY_DIR} --cli $<TARGET_FILE:tetrabot_cli>
                 --chromium ${TETRABOT_CHROMIUM})
set_tests_properties(viewer_browser PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium)
# the pages `tetrabot report` writes (an evolve run's, with the viewer, and the
# experiments'), made by the CLI in a fresh directory, in the same browser
add_test(NAME report_browser
         COMMAND ${TETRABOT_NODE} ${PROJECT_SOURCE_DIR}/tests/web/report_test.mjs
                 --build ${PROJECT_BINARY_DIR} --cli $<TARGET_FILE:tetrabot_cli>
                 --chromium ${TETRABOT_CHROMIUM}
                 --experiments ${PROJECT_SOURCE_DIR}/experiments)
set_tests_properties(report_browser PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium)
# text from files (names, paths, notes, labels holding HTML and script) shown
# as text in the viewer's page and both reports, never run (issue 19)
add_test(NAME escape_browser
         COMMAND ${TETRABOT_NODE} ${PROJECT_SOURCE_DIR}/tests/web/escape_test.mjs
                 --build ${PROJECT_BINARY_DIR} --cli $<TARGET_FILE:tetrabot_cli>
                 --chromium ${TETRABOT_CHROMIUM} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(escape_browser PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium)

# `tetrabot view --video` (issue: videos): short replays rendered to MP4 and
# GIF by the CLI (headless chromium, no node), checked with ffprobe and ffmpeg
find_program(TETRABOT_FFMPEG ffmpeg)
find_program(TETRABOT_FFPROBE ffprobe)
add_test(NAME video_browser
         COMMAND ${TETRABOT_NODE} ${PROJECT_SOURCE_DIR}/tests/web/video_test.mjs
                 --cli $<TARGET_FILE:tetrabot_cli> --chromium ${TETRABOT_CHROMIUM}
                 --ffmpeg ${TETRABOT_FFMPEG} --ffprobe ${TETRABOT_FFPROBE})
set_tests_properties(video_browser PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium
                     LABELS browser)

# the install (issue 18): cmake --install into a temporary prefix, a consumer
# project built against it (one episode, every header alone) and the Debian
# packages cpack -G DEB makes, installed into a throw-away root
# (tests/install/install_test.sh); with the Python module, its import from
# the prefix and its package
if(TETRABOT_PYTHON)
  set(_install_python ${Python3_EXECUTABLE} ${TETRABOT_PYTHON_INSTALL_DIR})
else()
  set(_install_python none none)
endif()
add_test(NAME install_package
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${CMAKE_CPACK_COMMAND} ${CMAKE_GENERATOR}
                 ${CMAKE_CXX_COMPILER} ${CMAKE_INSTALL_LIBDIR} ${PROJECT_VERSION}
                 ${_install_python})
set_tests_properties(install_package PROPERTIES LABELS install TIMEOUT 600)
