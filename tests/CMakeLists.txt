# tests/: GoogleTest suites under ctest, labelled `unit` (seconds), `physics` (minutes) and
# `validation` (published references at full resolution, tens of minutes: not in the default
# suite; `ctest --test-dir build -L validation`, or `bash scripts/setup.sh validate`).
# Each test process runs one OpenMP thread: ctest -j2 fills both cores with two tests, and
# two 2-thread processes on 2 cores made spin-waiting OpenMP regions 100x slower.
find_package(GTest REQUIRED)
include(GoogleTest)

# Tests labelled `validation` are registered (and built) only with -DLBSTALL_VALIDATION=ON, so
# that a plain `ctest` never runs them: they take tens of minutes, and one of them fails on
# purpose where the code is outside a published band (issue 15).
# Every test gets a label, one OpenMP thread and a TIMEOUT, so that a hang fails in minutes.
# The timeouts are about 4x the longest time measured (AMD EPYC, 2 cores, ctest -j2; the
# slowest machine seen was 2-3x slower): unit GoogleTest cases 120 s, physics ones 600 s
# (the longest, the pitching airfoil, 40 s), scripts as given where they are registered.
set(LBSTALL_GTEST_TIMEOUT_unit 120)
set(LBSTALL_GTEST_TIMEOUT_physics 600)
set(LBSTALL_GTEST_TIMEOUT_validation 1800)
function(lbstall_test name label)
  if(label STREQUAL "validation" AND NOT LBSTALL_VALIDATION)
    return()
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lbstall_lbm lbstall_driver GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
                       TIMEOUT ${LBSTALL_GTEST_TIMEOUT_${label}} ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()
# A test driven from the outside (a script running the case binaries): name, label, timeout
# in seconds, then the command. A script that cannot run here (a missing privilege) exits
# 77 and is reported as skipped, not passed.
function(lbstall_script_test name label timeout)
  if(label STREQUAL "validation" AND NOT LBSTALL_VALIDATION)
    return()
  endif()
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout} SKIP_RETURN_CODE 77
                       ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

lbstall_test(test_collision unit test_collision.cpp)
lbstall_test(test_geometry unit test_geometry.cpp)
target_link_libraries(test_geometry PRIVATE lbstall_boundary)
lbstall_test(test_taylor_green physics test_taylor_green.cpp)
lbstall_test(test_shear_layer physics test_shear_layer.cpp)
lbstall_test(test_io unit test_io.cpp)
# test_io reads the file back through the HDF5 C API itself, so it needs HDF5 directly.
target_link_libraries(test_io PRIVATE lbstall_io ${HDF5_C_LIBRARIES})
target_include_directories(test_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})

# Case binaries driven from the outside: bad input and the run-file layout.
lbstall_script_test(taylor_green_bad_input unit 60 ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.sh
         $<TARGET_FILE:taylor_green>
         "--bogus 1 --> --bogus" "--n 4 --> --n" "--n abc --> --n" "--n 2.5 --> --n" "--re 0 --> --re"
         "--re -1 --> --re" "--ma 0.3 --> --ma" "--ma 0 --> --ma" "--tau 0.5 --> --tau"
         "--tau 0.3 --collision bgk --> --tau" "--collision foo --> --collision"
         "--real half --> --real" "--t-end 0 --> --t-end" "--t-end nan --> --t-end"
         "--threads -1 --> --threads" "--out --> --out" "--n --> --n" "--n 1e99 --> --n"
         "--n 8 --t-end 0.05 --threads 4096 ==> --threads: warning: 4096 is more than the")
lbstall_script_test(taylor_green_run_file unit 60 ${CMAKE_CURRENT_SOURCE_DIR}/check_taylor_green_run.sh
         $<TARGET_FILE:taylor_green> ${PROJECT_SOURCE_DIR}/postproc)
lbstall_test(test_refinement physics test_refinement.cpp)
lbstall_test(test_channel physics test_channel.cpp)
lbstall_test(test_grid_io unit test_grid_io.cpp)
target_link_libraries(test_grid_io PRIVATE lbstall_io ${HDF5_C_LIBRARIES})
target_include_directories(test_grid_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
lbstall_test(test_walls physics test_walls.cpp)
target_link_libraries(test_walls PRIVATE lbstall_boundary)
lbstall_test(test_moving_body physics test_moving_body.cpp)
target_link_libraries(test_moving_body PRIVATE lbstall_boundary)
lbstall_test(test_moving_body_validation validation test_moving_body_validation.cpp)
if(LBSTALL_VALIDATION)
  target_link_libraries(test_moving_body_validation PRIVATE lbstall_boundary)
endif()
lbstall_test(test_airfoil_stability physics test_airfoil_stability.cpp)
target_link_libraries(test_airfoil_stability PRIVATE lbstall_boundary)
# Schäfer-Turek 2D-1: cd, dp in the published bands and cl's convergence trend at D = 20, 30
# (~40 s at 1 thread); all three bands at D = 60 under `validation` (~4 min).
lbstall_script_test(cylinder_benchmark physics 400 ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_benchmark.sh $<TARGET_FILE:cylinder> default)
lbstall_script_test(cylinder_benchmark_bands validation 2400 ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_benchmark.sh $<TARGET_FILE:cylinder> validation)
# The same bands with KBC, the airfoil cases' operator: a test that fails where the code is
# outside a band (issue 15): measured at D = 60 cd 5.5822 and cl 0.01083 inside, dp 2.9211
# outside [2.93, 2.94] (2.899 at D = 40: docs/validation.md), 6.5 min at 1 thread.
lbstall_script_test(cylinder_benchmark_bands_kbc validation 3600 ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_benchmark.sh $<TARGET_FILE:cylinder> validation kbc)
lbstall_script_test(cylinder_bad_input unit 60 ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.sh
         $<TARGET_FILE:cylinder>
         "--bogus 1 --> --bogus" "--setup box --> --setup" "--motion spin --> --motion" "--re 0 --> --re"
         "--re -3 --> --re" "--cells-per-diameter 2 --> --cells-per-diameter"
         "--cells-per-diameter 25 --> --cells-per-diameter" "--cells-per-diameter x --> --cells-per-diameter"
         "--u-lattice 0.5 --> --u-lattice" "--re 1e9 --> --re" "--collision foo --> --collision"
         "--refill magic --> --refill" "--levels 3 --> --levels" "--freestream 0 --> --freestream"
         "--setup unconfined --center-x 0.2 --> --center-x"
         "--setup unconfined --motion oscillating --amplitude 8 --> --amplitude"
         "--motion oscillating --amplitude 1.8 --> --amplitude" "--motion oscillating --frequency 0 --> --frequency"
         "--motion translating --t-end 100 --> --t-end" "--t-end 0 --> --t-end" "--ramp 50 --> --ramp"
         "--sample-every -1 --> --sample-every" "--threads -2 --> --threads" "--real half --> --real"
         "--setup unconfined --kick -1 --> --kick" "--kick 5 --> --kick")
lbstall_script_test(static_airfoil_bad_input unit 60 ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.sh
         $<TARGET_FILE:static_airfoil>
         "--bogus 1 --> --bogus" "--naca 00x2 --> --naca" "--naca 12 --> --naca" "--naca 0000 --> --naca"
         "--alpha 95 --> --alpha" "--re 0 --> --re" "--re 1e9 --> --re" "--ma 0.5 --> --ma"
         "--cells-per-chord 8 --> --cells-per-chord" "--levels 0 --> --levels" "--levels 9 --> --levels"
         "--domain 2 --> --domain" "--domain 5 --levels 6 --sponge 1 --> --domain" "--pad 0 --> --pad"
         "--level-margin -1 --> --level-margin" "--sponge 3 --domain 8 --> --sponge" "--collision foo --> --collision"
         "--collision bgk --re 1e5 --> --re" "--t-end 0 --> --t-end" "--sample-every 0 --> --sample-every"
         "--snapshot-every -1 --> --snapshot-every" "--threads -1 --> --threads")
lbstall_script_test(static_airfoil_re1000 physics 600 ${CMAKE_CURRENT_SOURCE_DIR}/check_static_airfoil.sh $<TARGET_FILE:static_airfoil>)
lbstall_test(test_surface unit test_surface.cpp)
target_link_libraries(test_surface PRIVATE lbstall_boundary)
lbstall_script_test(cylinder_re40_surface physics 400 ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_re40.sh $<TARGET_FILE:cylinder>)
# Re = 100 shedding (St, mean cd, cl amplitude) against published 2-D values: rr at D = 20 in
# the default suite (~40 s at 1 thread), every operator at D = 20 and 40 under `validation`
# (~1-3 min each).
foreach(op bgk rr kbc)
  foreach(d 20 40)
    if(op STREQUAL "rr" AND d EQUAL 20)
      lbstall_script_test(cylinder_re100_${op}_${d} physics 400 ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_re100.sh
                          $<TARGET_FILE:cylinder> ${op} ${d})
    else()
      lbstall_script_test(cylinder_re100_${op}_${d} validation 1800 ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_re100.sh
                          $<TARGET_FILE:cylinder> ${op} ${d})
    endif()
  endforeach()
endforeach()
lbstall_script_test(static_airfoil_nose_patch physics 400 ${CMAKE_CURRENT_SOURCE_DIR}/check_nose_patch.sh $<TARGET_FILE:static_airfoil>)
lbstall_script_test(static_airfoil_surface physics 600 ${CMAKE_CURRENT_SOURCE_DIR}/check_airfoil_surface.sh $<TARGET_FILE:static_airfoil>)
lbstall_test(test_control unit test_control.cpp)
target_link_libraries(test_control PRIVATE lbstall_control)
lbstall_script_test(case_a_run_file physics 300 ${CMAKE_CURRENT_SOURCE_DIR}/check_case_a_run.sh $<TARGET_FILE:case_a>
         ${PROJECT_SOURCE_DIR}/postproc)
lbstall_script_test(case_a_bad_input unit 60 ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.sh
         $<TARGET_FILE:case_a>
         "--bogus 1 --> --bogus" "--control magic --> --control" "--preset huge --> --preset"
         "--alpha-target 95 --> --alpha-target" "--alpha-target -90 --> --alpha-target" "--alpha-target -11 --> --alpha-target"
         "--t-warm 9 --> --t-warm" "--t-end 0 --> --t-end" "--t-end -1 --> --t-end" "--blend-time 0 --> --blend-time"
         "--sigma-ctrl 0.1 --> --sigma-ctrl" "--naca 2412 --> --naca" "--re 0 --> --re" "--ma 0.4 --> --ma"
         "--cells-per-chord 8 --> --cells-per-chord" "--levels 12 --> --levels" "--collision x --> --collision"
         "--sensor-filter -1 --> --sensor-filter" "--t-settle -2 --> --t-settle" "--real half --> --real"
         "--threads -1 --> --threads" "--domain 2 --> --domain" "--nose-xi 0.03 --> --nose-xi"
         "--nose-levels 6 --> --nose-levels" "--nose-pad -1 --> --nose-pad" "--wake 9 --> --wake"
         "--nose-levels 3 --levels 1 --cells-per-chord 16 --domain 4 --> --nose-xi"
         "--sample-every 1e300 --> --sample-every" "--snapshot-every 1e300 --> --snapshot-every")
# Case B end to end (issue 15): both triggers (up stroke, negative stroke to -alpha_target),
# the trackers re-done from the file, closed-form kinematics, continuity at every junction,
# the postproc scripts. ~50 s of one core at the quick preset (docs/tests.md).
lbstall_script_test(case_b_run_file physics 600 ${CMAKE_CURRENT_SOURCE_DIR}/check_case_b_run.sh $<TARGET_FILE:case_b>
         ${PROJECT_SOURCE_DIR}/postproc)
# case_b's own flags (the motion's, the resumption's) and the shared ones it validates.
lbstall_script_test(case_b_bad_input unit 120 ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.sh
         $<TARGET_FILE:case_b>
         "--bogus 1 --> --bogus" "--pitch-rate 0.05 --> --pitch-rate" "--amplitude 95 --> --amplitude"
         "--amplitude nan --> --amplitude" "--omega 0 --> --omega" "--omega 6 --> --omega"
         "--omega 5 --amplitude 30 --> --omega" "--t-center 2e4 --> --t-center" "--t-width 0 --> --t-width"
         "--t-ramp 0 --> --t-ramp" "--alpha0 95 --> --alpha0" "--resume-length 0 --> --resume-length"
         "--resume-length -1 --> --resume-length" "--resume-epsilon 0.5 --> --resume-epsilon"
         "--resume-epsilon 0 --> --resume-epsilon" "--alpha-target 90 --> --alpha-target"
         "--blend-time 0 --> --blend-time" "--sigma-ctrl 0 --> --sigma-ctrl" "--sigma-ctrl -1 --> --sigma-ctrl"
         "--t-warm 25 --> --t-warm" "--control magic --> --control" "--preset huge --> --preset"
         "--t-end 0 --> --t-end" "--snapshot-alphas 1,x --> --snapshot-alphas"
         "--snapshot-times 1,,2 --> --snapshot-times" "--sensor-filter -1 --> --sensor-filter"
         "--naca 2412 --> --naca" "--threads -1 --> --threads")
# Long runs survive (issues 7, 15): restart bitwise (also across 1 and 2 threads: those
# commands set their own thread count), SIGKILL/SIGTERM/SIGINT, damaged checkpoints,
# divergence of Taylor-Green and of a body case.
lbstall_script_test(restart_and_crash_safety physics 600 ${CMAKE_CURRENT_SOURCE_DIR}/check_restart.sh
         $<TARGET_FILE:taylor_green> $<TARGET_FILE:case_a> $<TARGET_FILE:cylinder> $<TARGET_FILE:static_airfoil>
         ${PROJECT_SOURCE_DIR}/postproc)
# A disk filling up mid-run: needs a tmpfs mounted, so root with mount rights (the CI
# machine); exit 77 elsewhere, reported as skipped, not passed.
lbstall_script_test(disk_full integration 120 ${CMAKE_CURRENT_SOURCE_DIR}/check_disk_full.sh $<TARGET_FILE:taylor_green>)
# Every flag of every case binary driven with malformed values, unknown and repeated flags
# and conflicting combinations: exit 0 or 2 with one line naming a flag, never a crash or hang.
# Debian's interpreter first (the one that sees python3-numpy/h5py); the check scripts need
# it too, so its absence is a configuration error, not a test that quietly disappears.
find_program(LBSTALL_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(LBSTALL_PYTHON3 NAMES python3 REQUIRED)
lbstall_script_test(fuzz_flags integration 300 ${LBSTALL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_flags.py
                    $<TARGET_FILE:taylor_green> $<TARGET_FILE:cylinder> $<TARGET_FILE:static_airfoil>
                    $<TARGET_FILE:case_a> $<TARGET_FILE:case_b>)
# Config files: --write-config then --config repeats each binary's run bitwise; the file's
# keys are the flags and the run file's attributes; a flag beside --config wins.
lbstall_script_test(config_files integration 120 ${LBSTALL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_config.py
                    $<TARGET_FILE_DIR:case_a>)
# The flag reference docs/flags.md is what the binaries' --help prints now
# (scripts/flags_doc.py regenerates it).
lbstall_script_test(flags_doc integration 60 ${LBSTALL_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/flags_doc.py
                    $<TARGET_FILE_DIR:case_a> --check ${PROJECT_SOURCE_DIR}/docs/flags.md)
# The longest tests first (a clean clone has no CTest cost data to order them by): with
# -j2 the suite then ends with the short ones instead of waiting on a long one alone.
set_tests_properties(static_airfoil_re1000 static_airfoil_surface PROPERTIES COST 200)
set_tests_properties(restart_and_crash_safety fuzz_flags PROPERTIES COST 150)
set_tests_properties(case_b_run_file PROPERTIES COST 100)

lbstall_test(test_far_field physics test_far_field.cpp)
target_link_libraries(test_far_field PRIVATE lbstall_boundary)
# Every test here has a label and a timeout (read back from ctest itself, run on this
# folder: run on the top one it would overwrite the running suite's Testing/ log).
lbstall_script_test(suite_properties unit 60 ${LBSTALL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_suite_properties.py
                    ${CMAKE_CTEST_COMMAND} ${CMAKE_CURRENT_BINARY_DIR})
