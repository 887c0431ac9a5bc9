# One Catch2 executable per module, from tests/{unit,validation,regression,system}/<module>_*.cpp,
# so each module's tests can be added without touching this file. Tags: [unit],
# [validation], [regression], [system]. Every TEST_CASE becomes one ctest test.
include(Catch)

foreach(module dem theory fits cli)
  file(GLOB sources CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}_*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/validation/${module}_*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/regression/${module}_*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/system/${module}_*.cpp)
  if(NOT sources)
    continue()
  endif()
  set(target gouge_tests_${module})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE Catch2::Catch2WithMain gouge_support)
  if(module STREQUAL "cli")
    target_link_libraries(${target} PRIVATE gouge_dem gouge_theory gouge_fits)
    add_dependencies(${target} gouge)
  else()
    target_link_libraries(${target} PRIVATE gouge_${module})
  endif()
  if(module STREQUAL "fits")
    target_link_libraries(${target} PRIVATE gouge_theory)
  endif()
  target_compile_definitions(${target} PRIVATE
    GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GOUGE_BINARY="$<TARGET_FILE:gouge>")
  # Passive OpenMP waiting: ctest -j runs tests side by side, and spinning threads of one
  # test would starve the others (a 2-thread test took 168 s instead of 6 s on 2 cores).
  # A test that cannot run in this build exits with 77 (tests/skip.hpp): ctest shows a skip.
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${target} TEST_PREFIX "${module}: "
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" SKIP_RETURN_CODE 77)
endforeach()

# Tests that need matplotlib are hidden from discovery (Catch tag [.png]); each module runs
# them through this wrapper, which reports SKIP to ctest (exit 77) when matplotlib is missing
# instead of passing silently.
foreach(module fits cli)
  if(TARGET gouge_tests_${module})
    add_test(NAME "${module}: PNG plots (needs matplotlib)"
             COMMAND sh -c "/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1 || { echo 'SKIP: matplotlib is not installed for /usr/bin/python3'; exit 77; }; exec \"$0\" '[png]'"
                     $<TARGET_FILE:gouge_tests_${module}>)
    set_tests_properties("${module}: PNG plots (needs matplotlib)" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endif()
endforeach()
