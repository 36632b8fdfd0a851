# The bridge's tests (tests/bridge): the messages and `eventfleet fleet` in C++ (test_bridge), and a second
# DDS vendor's reader of our poses: Fast DDS from Debian (libfastrtps-dev), built here, run by test_bridge.
# Included from tests/CMakeLists.txt.
ef_test(bridge ef_bridge ef_server)
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)
add_executable(fastdds_pose_reader ${CMAKE_CURRENT_SOURCE_DIR}/bridge/fastdds/pose_reader.cpp)
target_link_libraries(fastdds_pose_reader PRIVATE fastrtps fastcdr)
# Fast DDS's headers do not build warning-free under -Wpedantic -Werror.
target_compile_options(fastdds_pose_reader PRIVATE -Wno-error -w)
# Another vendor's program, not ours to sanitize: ASan reports Fast DDS's own allocations across its
# uninstrumented library (new-delete-type-mismatch inside TypeSupport).
target_compile_options(fastdds_pose_reader PRIVATE -fno-sanitize=all)
target_link_options(fastdds_pose_reader PRIVATE -fno-sanitize=all)
add_dependencies(test_bridge fastdds_pose_reader)
target_compile_definitions(test_bridge PRIVATE EVENTFLEET_FASTDDS_READER="$<TARGET_FILE:fastdds_pose_reader>")
# Crazyswarm2's server with simulated Crazyflies, for `--backend crazyswarm2` (bridge/crazyswarm2/stand_in.cpp).
add_executable(crazyswarm2_stand_in ${CMAKE_CURRENT_SOURCE_DIR}/bridge/crazyswarm2/stand_in.cpp)
target_link_libraries(crazyswarm2_stand_in PRIVATE ef_bridge ef_scenario ef_control ef_vehicle nlohmann_json::nlohmann_json)
add_dependencies(test_bridge crazyswarm2_stand_in)
target_compile_definitions(test_bridge PRIVATE EVENTFLEET_CRAZYSWARM2_STAND_IN="$<TARGET_FILE:crazyswarm2_stand_in>")
