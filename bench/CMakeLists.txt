find_package(benchmark REQUIRED)
add_executable(tetrabot_bench episode_bench.cc bare_ode_episode.cc evaluator_bench.cc)
target_link_libraries(tetrabot_bench PRIVATE tetrabot tetrabot_warnings PkgConfig::ODE TBB::tbb
                      benchmark::benchmark_main)
if(TETRABOT_MUJOCO)
  # the bare MuJoCo loop, the reference for the project's MuJoCo episode
  target_sources(tetrabot_bench PRIVATE bare_mujoco_episode.cc)
  target_link_libraries(tetrabot_bench PRIVATE mujoco::mujoco)
endif()
