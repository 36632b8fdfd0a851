# The middleware seam (DESIGN.md, bridge/): Cyclone DDS from Debian (cyclonedds-dev, cyclonedds-tools for
# idlc), the ROS 2 messages and eventfleet_msgs compiled from src/bridge/idl at build time.
# Included from src/CMakeLists.txt.
enable_language(C)  # idlc writes C
find_package(CycloneDDS REQUIRED)
set(ef_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/bridge/idl)
file(GLOB_RECURSE ef_idl_files CONFIGURE_DEPENDS ${ef_idl_dir}/*.idl)
idlc_generate(TARGET ef_bridge_types FILES ${ef_idl_files} BASE_DIR ${ef_idl_dir} INCLUDES ${ef_idl_dir}
              WARNINGS no-implicit-extensibility)
# The generated C, once, in a library of its own (idlc's target hands its sources to every consumer).
get_target_property(ef_idl_sources ef_bridge_types INTERFACE_SOURCES)
get_target_property(ef_idl_include ef_bridge_types INTERFACE_INCLUDE_DIRECTORIES)
add_library(ef_bridge_msgs STATIC ${ef_idl_sources})
add_dependencies(ef_bridge_msgs ef_bridge_types_generate)
target_include_directories(ef_bridge_msgs PUBLIC ${ef_idl_include})
target_link_libraries(ef_bridge_msgs PUBLIC CycloneDDS::ddsc)
file(GLOB ef_bridge_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bridge/*.cpp)
add_library(ef_bridge STATIC ${ef_bridge_srcs})
target_include_directories(ef_bridge PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(ef_bridge PUBLIC ef_bridge_msgs ef_sim ef_core)
# Like the ground station's, the bridge's library stays inside the program (not installed).
