# The ground station (issue 6): library ef_server, with the page of web/ bundled by esbuild and
# embedded into it at build time. Included from src/CMakeLists.txt.
find_path(EF_WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)
find_path(EF_ASIO_INCLUDE asio.hpp REQUIRED)
find_program(EF_NPM npm REQUIRED)
find_program(EF_NODE node REQUIRED)

set(ef_web_dir ${PROJECT_SOURCE_DIR}/web)
set(ef_web_out ${CMAKE_CURRENT_BINARY_DIR}/web)
# npm ci once per package-lock.json, shared by every build folder (the stamp lives in node_modules/).
set(ef_web_stamp ${ef_web_dir}/node_modules/.eventfleet-ci.stamp)
add_custom_command(
  OUTPUT ${ef_web_stamp}
  COMMAND ${EF_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${ef_web_stamp}
  WORKING_DIRECTORY ${ef_web_dir}
  DEPENDS ${ef_web_dir}/package.json ${ef_web_dir}/package-lock.json
  COMMENT "npm ci (web/)"
  VERBATIM)
file(GLOB ef_web_sources CONFIGURE_DEPENDS ${ef_web_dir}/src/*.ts)
add_custom_command(
  OUTPUT ${ef_web_out}/app.js
  COMMAND ${ef_web_dir}/node_modules/.bin/esbuild src/main.ts --bundle --minify --target=es2020
          --log-level=warning --outfile=${ef_web_out}/app.js
  WORKING_DIRECTORY ${ef_web_dir}
  DEPENDS ${ef_web_stamp} ${ef_web_sources}
  COMMENT "esbuild: bundling the ground station page"
  VERBATIM)
set(ef_web_assets ${CMAKE_CURRENT_BINARY_DIR}/server/web_assets.cpp)
add_custom_command(
  OUTPUT ${ef_web_assets}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ef_web_assets}
          -DINDEX_HTML=${ef_web_dir}/index.html -DAPP_JS=${ef_web_out}/app.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/server/embed.cmake
  DEPENDS ${ef_web_dir}/index.html ${ef_web_out}/app.js ${CMAKE_CURRENT_SOURCE_DIR}/server/embed.cmake
  COMMENT "embedding the page"
  VERBATIM)

file(GLOB ef_server_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp)
add_library(ef_server STATIC ${ef_server_sources} ${ef_web_assets})
target_include_directories(ef_server PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(ef_server SYSTEM PRIVATE ${EF_WEBSOCKETPP_INCLUDE} ${EF_ASIO_INCLUDE})
target_compile_definitions(ef_server PRIVATE ASIO_STANDALONE)
target_link_libraries(ef_server PUBLIC ef_sim ef_scenario ef_core nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB Threads::Threads)
target_link_libraries(eventfleet PRIVATE ef_server)
# websocketpp 0.8.2 does not compile as C++20 (template-ids on constructors, removed in C++20), so its
# one translation unit is C++17; nothing it shares with the rest uses C++20 features.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/server/web_server.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
