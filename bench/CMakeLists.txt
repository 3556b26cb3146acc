# bench/: Google Benchmark binaries of the collide-stream kernels (see bench_kernels.cpp).
find_package(benchmark REQUIRED)
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE lbstall_lbm benchmark::benchmark)
add_executable(bench_refinement bench_refinement.cpp)
target_link_libraries(bench_refinement PRIVATE lbstall_lbm benchmark::benchmark)
add_executable(bench_body bench_body.cpp)
target_link_libraries(bench_body PRIVATE lbstall_boundary lbstall_cases_common lbstall_control benchmark::benchmark)
