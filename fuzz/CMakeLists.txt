# The fuzzed input paths (fuzz/README.md). ef_fuzz_harness is always built: the ordinary suite replays
# the seeds and every regression through it (tests/fuzz/). The libFuzzer programs need clang and
# -DEVENTFLEET_FUZZ=ON (scripts/fuzz.sh).
add_library(ef_fuzz_harness STATIC harnesses.cpp http_harness.cpp station_fixture.cpp)
target_include_directories(ef_fuzz_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(ef_fuzz_harness SYSTEM PRIVATE ${EF_WEBSOCKETPP_INCLUDE} ${EF_ASIO_INCLUDE})
target_compile_definitions(ef_fuzz_harness PRIVATE ASIO_STANDALONE EVENTFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ef_fuzz_harness PUBLIC ef_server ef_scenario ef_core)
# websocketpp's parser does not compile as C++20 (see src/server/server.cmake).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/http_harness.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

if(EVENTFLEET_FUZZ)
  foreach(harness scenario movingai_map movingai_scen http_request foxglove_message)
    add_executable(fuzz_${harness} fuzz_${harness}.cpp)
    target_link_libraries(fuzz_${harness} PRIVATE ef_fuzz_harness)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
