cmake_minimum_required(VERSION 3.25)
project(eventfleet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent code throughout, so that the libraries can go into a shared module (Python).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EVENTFLEET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EVENTFLEET_BENCH "Build the Google Benchmark programs under bench/" ON)
option(EVENTFLEET_MPI "Build `eventfleet sweep` with MPI (Debian's Open MPI), to spread sweeps over processes and hosts" ON)
option(EVENTFLEET_PYTHON "Build the Python module eventfleet (pybind11, for Debian's /usr/bin/python3)" ON)
option(EVENTFLEET_EXAMPLES "Build the numbered examples under examples/ (and test that they run)" ON)
option(EVENTFLEET_TSAN "Build with ThreadSanitizer (the threaded parts' tests: scripts/test.sh's tsan step)" OFF)
option(EVENTFLEET_FUZZ "Build the libFuzzer programs under fuzz/ (clang; everything instrumented, ASan and UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(EVENTFLEET_SANITIZE)
  # -O1 keeps the sanitized suite fast enough for CI; it is still a Debug build (assertions on, -g).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

if(EVENTFLEET_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g -O1)
  # asio's handler fences are std::atomic_thread_fence, which ThreadSanitizer does not model (gcc refuses
  # them under it); its scheduler's mutex orders the handlers the server posts across threads.
  add_compile_definitions(ASIO_DISABLE_FENCED_BLOCK)
  add_link_options(-fsanitize=thread)
endif()
if(EVENTFLEET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EVENTFLEET_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz.sh)")
  endif()
  # Coverage for libFuzzer in every library, the sanitizers that turn a silent fault into a finding.
  # Warnings stay warnings: this build is for finding inputs, and gcc's -Werror build guards the code.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g -O1 -Wno-error)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# MCAP logs' chunk compression (src/io/mcap): Debian's libzstd-dev and liblz4-dev.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# The ground station's regions messages (src/server/bounded_deflate.*): Debian's zlib1g-dev.
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# The process's one thread pool (core/parallel.hpp): Debian's oneTBB. Not under ThreadSanitizer, where the
# pool's parts run on threads of their own (core/parallel.cpp says why).
if(NOT EVENTFLEET_TSAN)
  find_package(TBB REQUIRED)
endif()
if(EVENTFLEET_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
if(EVENTFLEET_PYTHON AND (EVENTFLEET_SANITIZE OR EVENTFLEET_TSAN))
  # A sanitized module would need the sanitizer runtime preloaded into the interpreter.
  message(STATUS "eventfleet: the Python module is not built under the sanitizers")
  set(EVENTFLEET_PYTHON OFF)
endif()
if(EVENTFLEET_PYTHON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for (Debian's)")
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
endif()

# Where the shared benchmark data lives (never copied into this tree).
set(EVENTFLEET_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Outside benchmark data")

add_subdirectory(src)
add_subdirectory(fuzz)

enable_testing()
add_subdirectory(tests)
if(EVENTFLEET_EXAMPLES)
  add_subdirectory(examples)
endif()
if(EVENTFLEET_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
