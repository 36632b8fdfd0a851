// Runs the real eventfleet binary for the end-to-end suites: exit status, stdout and stderr apart.
#pragma once

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace ef::test {

struct Result {
  int status = -1;  // the exit status, or -1 if the program did not exit normally
  std::string out, err;
};

// Runs a shell command line; its stderr is kept apart from its stdout.
inline Result run_command(const std::string& command) {
  namespace fs = std::filesystem;
  // One file per call: commands may run at once from several threads.
  static std::atomic<int> calls{0};
  const fs::path err_file = fs::temp_directory_path() /
                            ("eventfleet-cli-" + std::to_string(::getpid()) + "-" + std::to_string(calls++) + ".err");
  const std::string cmd = command + " 2>" + err_file.string();
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err_file);
  return r;
}

inline Result run_eventfleet(const std::string& args) { return run_command(std::string(EVENTFLEET_BINARY) + " " + args); }

}  // namespace ef::test
