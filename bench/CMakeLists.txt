find_package(benchmark REQUIRED)
add_executable(tetrabot_bench episode_bench.cc bare_ode_episode.cc evaluator_bench.cc
                              engines_bench.cc native_memory_bench.cc)
target_link_libraries(tetrabot_bench PRIVATE tetrabot tetrabot_warnings PkgConfig::ODE TBB::tbb
                      benchmark::benchmark_main)
# native_memory_bench.cc includes the native kernel's headers (from src/, by
# a relative path) for sizeof only, in a namespace of its own; the kernel's
# flags keep its vector types as the engine compiles them
set_source_files_properties(native_memory_bench.cc PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-Wno-psabi")
if(TETRABOT_MUJOCO)
  # the bare MuJoCo loop, the reference for the project's MuJoCo episode
  target_sources(tetrabot_bench PRIVATE bare_mujoco_episode.cc)
  target_link_libraries(tetrabot_bench PRIVATE mujoco::mujoco)
endif()
