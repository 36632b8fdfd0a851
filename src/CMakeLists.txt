# One static library per block of the paper's diagrams (Figs. 1 and 4).
# Sources are globbed so that a new file in a block's folder needs no edit here. A `dir` ending in `/.`
# takes that folder's own files only (the Group and Individual Systems, whose modules are subfolders).
function(ef_library name dir)
  if(dir MATCHES "/\\.$")
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  else()
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  endif()
  if(srcs)
    add_library(ef_${name} STATIC ${srcs})
    target_include_directories(ef_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                 $<INSTALL_INTERFACE:include/eventfleet>)
    target_link_libraries(ef_${name} PUBLIC ${ARGN})
  else()
    add_library(ef_${name} INTERFACE)
    target_include_directories(ef_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                    $<INSTALL_INTERFACE:include/eventfleet>)
    target_link_libraries(ef_${name} INTERFACE ${ARGN})
  endif()
  set_property(GLOBAL APPEND PROPERTY EF_LIBRARIES ef_${name})
endfunction()

ef_library(core       core                  Eigen3::Eigen fmt::fmt Threads::Threads)   # value types: no file format in here
if(NOT EVENTFLEET_TSAN)
  target_link_libraries(ef_core PRIVATE TBB::tbb)  # core/parallel.cpp's pool
endif()
ef_library(scenario   scenario              ef_core)                  # reading scenario files
target_link_libraries(ef_scenario PRIVATE yaml-cpp)
ef_library(coverage   group/coverage        ef_core Threads::Threads)
# The travel-time integrand's square roots vectorise only without errno (their arguments are >= 0).
set_source_files_properties(group/coverage/travel_run.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
ef_library(planning   individual/planning   ef_core)
ef_library(vehicle    vehicle               ef_core)
ef_library(control    individual/control    ef_vehicle ef_core)
ef_library(following  individual/following  ef_core)
ef_library(avoidance  individual/avoidance  ef_core)
ef_library(io         io                    ef_core PkgConfig::CAIRO nlohmann_json::nlohmann_json)
target_link_libraries(ef_io PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)  # io/mcap: the chunks' compression
ef_library(dispatch   group/dispatch        ef_coverage ef_planning ef_core)
ef_library(group      group/.               ef_dispatch ef_coverage ef_core)          # Fig. 1
ef_library(individual individual/.          ef_planning ef_following ef_control ef_vehicle ef_core)  # Fig. 4
ef_library(sim        sim                   ef_group ef_individual ef_avoidance ef_io ef_core)
ef_library(sweep      sweep                 ef_sim ef_core nlohmann_json::nlohmann_json Threads::Threads)  # cli.md `sweep`
ef_library(commands   commands              ef_sim ef_group ef_individual ef_planning ef_coverage ef_core nlohmann_json::nlohmann_json)  # the commands' documents
if(EVENTFLEET_MPI)
  target_link_libraries(ef_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ef_sweep PRIVATE EVENTFLEET_HAVE_MPI=1)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/bridge/bridge.cmake)  # DDS: `eventfleet fleet`, `ground`, `uav`

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(eventfleet ${app_srcs})
target_link_libraries(eventfleet PRIVATE ef_bridge ef_scenario ef_commands ef_sweep ef_sim ef_group ef_individual ef_io ef_dispatch ef_coverage ef_planning ef_control
                      ef_following ef_avoidance ef_vehicle ef_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(eventfleet PRIVATE EVENTFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The built-in scenarios of `coverage` and `run`, embedded from their files (app/builtin_scenarios.hpp).
set(ef_builtin_scenarios paper-fig3 paper-fig8)
set(ef_builtin_files "")
foreach(name IN LISTS ef_builtin_scenarios)
  list(APPEND ef_builtin_files ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml)
endforeach()
list(JOIN ef_builtin_scenarios "," ef_builtin_names)
set(ef_builtin_data ${CMAKE_CURRENT_BINARY_DIR}/app/builtin_scenarios_data.cpp)
add_custom_command(
  OUTPUT ${ef_builtin_data}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ef_builtin_data} -DDIR=${PROJECT_SOURCE_DIR}/scenarios
          -DNAMES=${ef_builtin_names} -P ${CMAKE_CURRENT_SOURCE_DIR}/app/embed_scenarios.cmake
  DEPENDS ${ef_builtin_files} ${CMAKE_CURRENT_SOURCE_DIR}/app/embed_scenarios.cmake
  COMMENT "embedding the built-in scenarios"
  VERBATIM)
target_sources(eventfleet PRIVATE ${ef_builtin_data})

# The ground station in a browser (issue 6): ef_server and the embedded page; eventfleet links it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/server.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/server/server.cmake)
endif()

# The Python module `eventfleet` (cli.md, "Python"): build/<config>/python/eventfleet*.so.
if(EVENTFLEET_PYTHON)
  pybind11_add_module(ef_python MODULE ${CMAKE_CURRENT_SOURCE_DIR}/python/module.cpp)
  target_link_libraries(ef_python PRIVATE ef_commands ef_sweep ef_scenario ef_sim ef_core nlohmann_json::nlohmann_json)
  set_target_properties(ef_python PROPERTIES OUTPUT_NAME eventfleet LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
endif()

# `cmake --install`: the program, the blocks as static libraries with their headers and a CMake package
# (find_package(eventfleet) -> eventfleet::eventfleet, or one block: eventfleet::ef_coverage, ...), and
# the Python module. The ground station's library stays inside the program.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
get_property(ef_libraries GLOBAL PROPERTY EF_LIBRARIES)
add_library(ef_all INTERFACE)
target_link_libraries(ef_all INTERFACE ${ef_libraries})
set_target_properties(ef_all PROPERTIES EXPORT_NAME eventfleet)
install(TARGETS eventfleet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${ef_libraries} ef_all EXPORT eventfleetTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION include/eventfleet
        FILES_MATCHING PATTERN "*.hpp" PATTERN "server" EXCLUDE PATTERN "bridge" EXCLUDE PATTERN "app" EXCLUDE PATTERN "python" EXCLUDE)
install(EXPORT eventfleetTargets NAMESPACE eventfleet:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/eventfleet)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/eventfleetConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/eventfleetConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/eventfleet)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/eventfleetConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/eventfleetConfig.cmake ${PROJECT_BINARY_DIR}/eventfleetConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/eventfleet)
if(EVENTFLEET_PYTHON)
  # Debian's python3 looks in /usr/lib/python3/dist-packages (and /usr/local/lib/python3/dist-packages).
  install(TARGETS ef_python LIBRARY DESTINATION lib/python3/dist-packages)
endif()
