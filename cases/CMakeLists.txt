# cases/: one binary per study case, each a thin main and its case-specific set-up: the
# validation cases (taylor_green, cylinder, static_airfoil) and the study (case_a, case_b,
# which share pitch_study). Case code composes lbm/, boundary/ and control/ through the run
# machinery of cases/driver/ (flags, run files, checkpoints, the body-in-a-grid driver); it
# never implements numerics itself.
add_subdirectory(driver)

add_executable(taylor_green taylor_green.cpp)
target_link_libraries(taylor_green PRIVATE lbstall_driver)
target_compile_definitions(taylor_green PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")

add_executable(cylinder cylinder.cpp)
target_link_libraries(cylinder PRIVATE lbstall_driver lbstall_boundary)
target_compile_definitions(cylinder PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")

add_executable(static_airfoil static_airfoil.cpp)
target_link_libraries(static_airfoil PRIVATE lbstall_driver lbstall_boundary)
target_compile_definitions(static_airfoil PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")

# The study: Case A and Case B share one run (pitch_study), with their defaults.
add_library(lbstall_study pitch_study.cpp)
target_link_libraries(lbstall_study PUBLIC lbstall_driver lbstall_boundary lbstall_control)
target_compile_definitions(lbstall_study PRIVATE LBSTALL_DEFAULT_REAL="${LBSTALL_REAL}")
foreach(study_case case_a case_b)
  add_executable(${study_case} ${study_case}.cpp)
  target_link_libraries(${study_case} PRIVATE lbstall_study)
endforeach()
