# One GoogleTest program per tested block: tests/<block>/*.cpp -> test_<block>, linked to ef_<block>.
find_package(GTest REQUIRED)

# GoogleTest's main, but a run with skipped tests exits 77 (ctest: "Skipped", not "Passed").
add_library(ef_test_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/main/test_main.cpp)
target_link_libraries(ef_test_main PUBLIC GTest::gtest)

function(ef_test block)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${block}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${block} ${srcs})
  target_link_libraries(test_${block} PRIVATE ${ARGN} ef_scenario ef_test_main GTest::gtest GTest::gmock
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${block} PRIVATE
    EVENTFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EVENTFLEET_SHARED_DATA="${EVENTFLEET_SHARED_DATA}"
    EVENTFLEET_BINARY="$<TARGET_FILE:eventfleet>")
  # A suite that runs the real binary (a source names EVENTFLEET_BINARY) depends on it, so it never tests
  # a stale one; the others must not wait for (or break with) it.
  file(GLOB sources_and_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${block}/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/${block}/*.hpp)
  foreach(source IN LISTS sources_and_headers)
    file(STRINGS ${source} runs_binary REGEX "EVENTFLEET_BINARY" LIMIT_COUNT 1)
    if(runs_binary)
      add_dependencies(test_${block} eventfleet)
      break()
    endif()
  endforeach()
  add_test(NAME ${block} COMMAND test_${block} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${block} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

ef_test(core       ef_core ef_vehicle)
ef_test(coverage   ef_coverage ef_core)
ef_test(planning   ef_planning ef_core)
ef_test(vehicle    ef_vehicle ef_core)
ef_test(control    ef_control ef_vehicle ef_core)
ef_test(following  ef_following ef_core)
ef_test(avoidance  ef_avoidance ef_individual ef_core)   # the wall barrier flies the full vehicle
ef_test(track      ef_sim)   # Figs. 10-11, swaps N = 2..32, random crossings (sizes: docs/avoidance.md)
ef_test(io         ef_io ef_core PkgConfig::ZSTD PkgConfig::LZ4)   # the figures; MCAP, read back with zstd and lz4
ef_test(group      ef_group ef_dispatch ef_core)
ef_test(sim        ef_sim)
if(EVENTFLEET_TSAN)
  # The fleet's threads alone, for the ThreadSanitizer step of scripts/test.sh (the whole suite is too slow there).
  add_test(NAME sim_threads COMMAND test_sim --gtest_filter=MissionThreads.* WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
ef_test(sweep      ef_sweep ef_sim ef_core)   # sweep files, the table, resuming, the run pool
ef_test(cli        ef_core)   # end-to-end: runs the real eventfleet binary
if(EVENTFLEET_MPI)
  target_compile_definitions(test_cli PRIVATE EVENTFLEET_HAVE_MPI=1)  # the sweep's mpirun test
endif()
ef_test(fuzz       ef_fuzz_harness)   # the fuzzers' seeds and regressions, replayed (fuzz/README.md)
ef_test(campaign   ef_sim ef_core)
ef_test(fleet      ef_sim)   # the fleet of VehicleNodes against the in-process fleet, bit for bit
include(${CMAKE_CURRENT_SOURCE_DIR}/bridge/bridge.cmake)  # DDS: messages, `eventfleet fleet` against `run`, Fast DDS   # randomized missions against the invariants (docs/campaign.md)
# The soak (docs/soak.md): 100 UAVs for minutes of simulated time, too slow for the sanitized build, whose
# suite does not list it.
if(NOT EVENTFLEET_SANITIZE)
  ef_test(soak     ef_sim ef_core)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/server/server.cmake OPTIONAL)  # the ground station (issue 6)
include(${CMAKE_CURRENT_SOURCE_DIR}/io/io.cmake)  # MCAP logs read by @mcap/core (docs/mcap.md)

# The Python module (cli.md, "Python"), with Debian's pytest, against the command line.
if(EVENTFLEET_PYTHON)
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EVENTFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};EVENTFLEET_BINARY=$<TARGET_FILE:eventfleet>;EVENTFLEET_SHARED_DATA=${EVENTFLEET_SHARED_DATA};MPLBACKEND=Agg")
endif()

# `cmake --install` and find_package(eventfleet) from another project (not under the sanitizers: the
# consumer would need their runtime too).
if(NOT EVENTFLEET_SANITIZE)
  add_test(NAME install_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
                                          ${CMAKE_CURRENT_BINARY_DIR}/consumer)
  if(EVENTFLEET_PYTHON)
    set_tests_properties(install_consumer PROPERTIES ENVIRONMENT "EVENTFLEET_EXPECT_PYTHON=1")
  endif()
endif()
