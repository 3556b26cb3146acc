# lbstall: a CPU-only, cache-optimized 2D lattice-Boltzmann code for dynamic-stall control studies.
cmake_minimum_required(VERSION 3.25)
project(lbstall VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LBSTALL_NATIVE "Compile for the build machine's ISA (-march=native)" ON)
# With LBSTALL_NATIVE=OFF, an ISA to compile for instead of the compiler's default, e.g.
# x86-64-v3 (AVX2 + FMA) for valgrind, which lacks AVX-512 (bench/callgrind_step.sh).
set(LBSTALL_MARCH "" CACHE STRING "With LBSTALL_NATIVE=OFF: -march value (empty: the compiler's default)")
option(LBSTALL_OPENMP "Use OpenMP threads over lattice rows" ON)
set(LBSTALL_REAL "double" CACHE STRING "Stored real type of the case binaries: float or double")
set_property(CACHE LBSTALL_REAL PROPERTY STRINGS float double)
if(NOT LBSTALL_REAL MATCHES "^(float|double)$")
  message(FATAL_ERROR "LBSTALL_REAL must be float or double, got '${LBSTALL_REAL}'")
endif()
option(LBSTALL_TESTS "Build the GoogleTest suite" ON)
option(LBSTALL_VALIDATION "Also register the long validation tests (ctest -L validation; bash scripts/setup.sh validate)" OFF)
option(LBSTALL_BENCH "Build the Google Benchmark kernels" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -std=c++20 (no GNU extensions) turns FMA contraction off in GCC; the kernels want it.
add_compile_options(-Wall -Wextra -fopenmp-simd -ffp-contract=fast)
if(LBSTALL_NATIVE AND NOT LBSTALL_MARCH STREQUAL "")
  message(FATAL_ERROR "LBSTALL_MARCH='${LBSTALL_MARCH}' needs -DLBSTALL_NATIVE=OFF (native would override it)")
endif()
if(NOT LBSTALL_MARCH STREQUAL "")
  add_compile_options(-march=${LBSTALL_MARCH})
endif()
if(LBSTALL_NATIVE)
  add_compile_options(-march=native)
  # GCC 12 defaults to 256-bit vectors even where AVX-512 exists; the compute-heavier RR and
  # KBC kernels run 1.2-1.5x faster with full-width vectors (bench/, measured in README).
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-march=native")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main(){}" LBSTALL_HAVE_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(LBSTALL_HAVE_AVX512)
    add_compile_options(-mprefer-vector-width=512)
  endif()
endif()

find_package(HDF5 REQUIRED COMPONENTS C)
# The case binaries' command line and config files (Debian: libcli11-dev, header-only).
find_package(CLI11 CONFIG REQUIRED)
if(LBSTALL_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# The code version written into every output file.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE LBSTALL_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LBSTALL_GIT)
  set(LBSTALL_GIT "unknown")
endif()
set(LBSTALL_VERSION_STRING "${PROJECT_VERSION}+${LBSTALL_GIT}")

add_subdirectory(lbm)
add_subdirectory(boundary)
add_subdirectory(control)
add_subdirectory(cases)
if(LBSTALL_TESTS)
  # CTest's standard module (not bare enable_testing): the BUILD_TESTING switch, the
  # DartConfiguration ctest's dashboards and --timeout defaults read.
  include(CTest)
  add_subdirectory(tests)
endif()
if(LBSTALL_BENCH)
  add_subdirectory(bench)
endif()
