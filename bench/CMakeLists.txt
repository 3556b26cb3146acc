# bench/: Google Benchmark binaries of the collide-stream kernels (see bench_kernels.cpp),
# and step_count, the study step's driver for the instruction count (callgrind_step.sh).
find_package(benchmark REQUIRED)
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE lbstall_lbm benchmark::benchmark)
add_executable(bench_refinement bench_refinement.cpp)
target_link_libraries(bench_refinement PRIVATE lbstall_lbm benchmark::benchmark)
add_executable(bench_body bench_body.cpp)
target_link_libraries(bench_body PRIVATE lbstall_boundary lbstall_driver lbstall_control benchmark::benchmark)

# Valgrind's client requests (Debian package valgrind) bracket the measured steps; without
# the header callgrind_step.sh collects inside step_count's measured_steps() instead.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h LBSTALL_HAVE_CALLGRIND_H)
add_executable(step_count step_count.cpp)
target_link_libraries(step_count PRIVATE lbstall_boundary lbstall_driver lbstall_control)
if(LBSTALL_HAVE_CALLGRIND_H)
  target_compile_definitions(step_count PRIVATE LBSTALL_HAVE_CALLGRIND_H=1)
endif()
