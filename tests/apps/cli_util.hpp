#pragma once
// Running the lightpaint program as a user does, for the command-line tests.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;
  std::string err;
};

inline fs::path temp_dir(const std::string& name) {
  std::random_device rd;
  const fs::path dir =
      fs::temp_directory_path() / ("lightpaint-cli-" + name + std::to_string(rd()));
  fs::create_directories(dir);
  return dir;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

inline Result run(const std::string& args) {
  const fs::path err = temp_dir("stderr") / "err.txt";
  const std::string cmd = std::string(LIGHTPAINT_BINARY) + " " + args + " 2>" + err.string();
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, slurp(err)};
}

// What `/usr/bin/python3 -c CODE` prints (an independent reader: Python's yaml, OpenCV's cv2), and
// its exit status.
inline Result python(const std::string& code) {
  std::string quoted = "'";
  for (char c : code) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  FILE* pipe = popen(("/usr/bin/python3 -c " + quoted + "'").c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, ""};
}

}  // namespace
