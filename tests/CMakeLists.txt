# Labels: `unit` (fast, every commit), `ci` (fast validation and command-line tests, run by tools/test and CI),
# `validation` (every validation test), `long` (validation runs of minutes to hours: tools/validate).
# Timeouts: at least 10 times a CI test's time on a quiet 2-core machine (docs/robustness.md lists both), so that
# the tests pass on a machine busy with other work (a 2-thread run beside one made CI's runs 5 times slower).
find_package(GTest REQUIRED)
include(GoogleTest)
find_program(PYTHON3 /usr/bin/python3 NAMES python3 REQUIRED NO_DEFAULT_PATH)
add_subdirectory(unit)

add_test(NAME cli COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.py)
set_tests_properties(cli PROPERTIES LABELS "ci" ENVIRONMENT "MPS=$<TARGET_FILE:mps>" TIMEOUT 1500)
# the wave-load tool's theory and per-wave extraction (tools/python/wave_loads.py) on values known by hand
add_test(NAME wave_loads COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wave_loads_test.py)
set_tests_properties(wave_loads PROPERTIES LABELS "unit" TIMEOUT 120)
# cmake --install into a temporary prefix, and the installed mps run from another folder
add_test(NAME install COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.py ${PROJECT_BINARY_DIR})
set_tests_properties(install PROPERTIES LABELS "ci" TIMEOUT 300)

# Each validation script runs a shipped case into build/validation/<name>, prints its figures and fails loudly.
function(mps_validation name script labels timeout)
  add_test(NAME validation.${name}
           COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/${script}/check.py --mps $<TARGET_FILE:mps>
                   --out ${PROJECT_BINARY_DIR}/validation/${name} ${ARGN})
  set_tests_properties(validation.${name} PROPERTIES LABELS "validation;${labels}" TIMEOUT ${timeout} PROCESSORS 2)
endfunction()
mps_validation(still_water still_water ci 900)
# the README's default case, to its end, from a copy of the repository with nothing beside it (what a user's clone
# has)
add_test(NAME validation.dam_break
         COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/in_clean_copy.py dam_break --mps $<TARGET_FILE:mps>
                 --out ${PROJECT_BINARY_DIR}/validation/dam_break)
set_tests_properties(validation.dam_break PROPERTIES LABELS "validation;ci" TIMEOUT 1200 PROCESSORS 2)
mps_validation(wall_force wall_force ci 600)
mps_validation(dam_break_schemes dam_break_schemes long 5400)
mps_validation(wave_flume wave_flume long 3600)
mps_validation(flap_flume flap_flume long 3600)
mps_validation(cases cases long 7200)
mps_validation(floating_box_quick floating_box ci 1800 --quick)
mps_validation(floating_box floating_box long 3600)
mps_validation(hadzic_flap hadzic_flap long 7200)
mps_validation(soak soak long 3600)
mps_validation(still_water_3d still_water_3d long 1800)
mps_validation(dam_break_3d_quick dam_break_3d ci 900 --quick)
mps_validation(dam_break_3d dam_break_3d long 14400)
mps_validation(piston_3d piston_3d long 3600)

# the case reader under libFuzzer for 30 s (its own clang build in build-fuzz/: tools/fuzz); longer runs by hand
add_test(NAME fuzz.case_reader COMMAND ${PROJECT_SOURCE_DIR}/tools/fuzz 30)
set_tests_properties(fuzz.case_reader PROPERTIES LABELS "ci" TIMEOUT 1800 PROCESSORS 2)

find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
if(CLANG_FORMAT)
  file(GLOB_RECURSE formatted CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.hpp ${PROJECT_SOURCE_DIR}/src/*.cpp
       ${PROJECT_SOURCE_DIR}/app/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
       ${PROJECT_SOURCE_DIR}/benchmarks/*.cpp)
  add_test(NAME format COMMAND ${CLANG_FORMAT} --dry-run --Werror ${formatted})
  set_tests_properties(format PROPERTIES LABELS "unit")
endif()
# the six schemes: a smoke test at the large time step in CI, the full study (minutes) in tools/validate
mps_validation(schemes_quick schemes ci 900 --quick)
# wave loads on the wall: the table and its hydrostatic part on a coarse run in CI, against theory in the long runs
mps_validation(wave_loads_quick wave_loads ci 900 --quick)
mps_validation(wave_loads wave_loads long 5400)
mps_validation(absorption absorption long 3600)
# active absorption at the piston: the wall case's piston reflection coefficient without and with it (issue 28)
add_test(NAME validation.absorption_active
         COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/absorption/active.py --mps $<TARGET_FILE:mps>
                 --out ${PROJECT_BINARY_DIR}/validation/absorption_active)
set_tests_properties(validation.absorption_active PROPERTIES LABELS "validation;long" TIMEOUT 3600 PROCESSORS 2)
# the floating box's free roll decay: period, restoring coefficient, damping and its shares (issue 27)
add_test(NAME validation.roll_decay
         COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/floating_box/roll_decay.py --mps $<TARGET_FILE:mps>
                 --out ${PROJECT_BINARY_DIR}/validation/roll_decay)
set_tests_properties(validation.roll_decay PROPERTIES LABELS "validation;long" TIMEOUT 10800 PROCESSORS 2)
# the box at rest and the still tank's own surface slope at l0 = 5 and 3.5 mm (issue 27)
add_test(NAME validation.still_box_resolution
         COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/floating_box/still_resolution.py --mps $<TARGET_FILE:mps>
                 --out ${PROJECT_BINARY_DIR}/validation/still_box_resolution)
set_tests_properties(validation.still_box_resolution PROPERTIES LABELS "validation;long" TIMEOUT 7200 PROCESSORS 2)
mps_validation(schemes schemes long 5400)
