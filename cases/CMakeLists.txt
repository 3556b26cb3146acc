# cases/: one binary per case, plus the small library they share (flags, progress, run files).
add_library(lbstall_cases_common cli.cpp run_support.cpp checkpoint.cpp)
target_include_directories(lbstall_cases_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lbstall_cases_common PUBLIC lbstall_io PRIVATE CLI11::CLI11)
target_compile_definitions(lbstall_cases_common PRIVATE LBSTALL_VERSION_STRING="${LBSTALL_VERSION_STRING}")

add_executable(taylor_green taylor_green.cpp)
target_link_libraries(taylor_green PRIVATE lbstall_cases_common)
target_compile_definitions(taylor_green PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")

add_executable(cylinder cylinder.cpp)
target_link_libraries(cylinder PRIVATE lbstall_cases_common lbstall_boundary)
target_compile_definitions(cylinder PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")

add_executable(static_airfoil static_airfoil.cpp)
target_link_libraries(static_airfoil PRIVATE lbstall_cases_common lbstall_boundary)
target_compile_definitions(static_airfoil PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")

# The study: Case A and Case B share one run (pitch_study), with their defaults.
add_library(lbstall_study pitch_study.cpp)
target_link_libraries(lbstall_study PUBLIC lbstall_cases_common lbstall_boundary lbstall_control)
target_compile_definitions(lbstall_study PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")
foreach(study_case case_a case_b)
  add_executable(${study_case} ${study_case}.cpp)
  target_link_libraries(${study_case} PRIVATE lbstall_study)
endforeach()
