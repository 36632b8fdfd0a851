# One GoogleTest program per tested block: tests/<block>/*.cpp -> test_<block>, linked to ef_<block>.
find_package(GTest REQUIRED)

function(ef_test block)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${block}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${block} ${srcs})
  target_link_libraries(test_${block} PRIVATE ${ARGN} ef_scenario GTest::gtest GTest::gmock GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${block} PRIVATE
    EVENTFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EVENTFLEET_SHARED_DATA="${EVENTFLEET_SHARED_DATA}"
    EVENTFLEET_BINARY="$<TARGET_FILE:eventfleet>")
  # Only the end-to-end suites run the real binary; unit suites must not wait for (or break with) it.
  if(block STREQUAL "cli")
    add_dependencies(test_${block} eventfleet)
  endif()
  add_test(NAME ${block} COMMAND test_${block} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

ef_test(core       ef_core ef_vehicle)
ef_test(coverage   ef_coverage ef_core)
ef_test(planning   ef_planning ef_core)
ef_test(vehicle    ef_vehicle ef_core)
ef_test(control    ef_control ef_vehicle ef_core)
ef_test(following  ef_following ef_core)
ef_test(avoidance  ef_avoidance ef_core)
ef_test(track      ef_sim)
ef_test(io         ef_io ef_core)
ef_test(group      ef_group ef_dispatch ef_core)
ef_test(sim        ef_sim)
ef_test(cli        ef_core)   # end-to-end: runs the real eventfleet binary
include(${CMAKE_CURRENT_SOURCE_DIR}/server/server.cmake OPTIONAL)  # the ground station (issue 6)
