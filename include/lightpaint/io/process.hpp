#pragma once
// The helper programs installed beside lightpaint (lightpaint-grab, lightpaint-video): what loads
// heavy shared libraries (OpenCV's video I/O, FFmpeg) runs in a process of its own, so that
// every other command starts without them.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace lightpaint {

/// `name` beside the running program (/proc/self/exe's folder). Throws InputError naming what to
/// install when it is not there.
std::filesystem::path sibling_program(const std::string& name);

/// Runs `argv` (no shell): `feed(write)` may write the program's standard input through
/// `write(bytes, size)` (false once the program has stopped reading); returns the exit status
/// (128 + the signal when killed) with the program's standard error in `err`, trailing newlines
/// removed.
int run_program(
    const std::vector<std::string>& argv, std::string& err,
    const std::function<void(const std::function<bool(const void*, std::size_t)>&)>& feed = {});

}  // namespace lightpaint
