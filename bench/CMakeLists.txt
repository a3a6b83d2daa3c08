find_package(benchmark REQUIRED)
add_executable(tetrabot_bench episode_bench.cc bare_ode_episode.cc evaluator_bench.cc)
target_link_libraries(tetrabot_bench PRIVATE tetrabot tetrabot_warnings PkgConfig::ODE TBB::tbb
                      benchmark::benchmark_main)
