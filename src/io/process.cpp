#include "lightpaint/io/process.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <thread>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace fs = std::filesystem;

fs::path sibling_program(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path p = (ec ? fs::path(".") : self.parent_path()) / name;
  if (!fs::is_regular_file(p, ec))
    throw InputError(p.string() +
                     " is missing: it is built and installed beside lightpaint "
                     "(cmake --install)");
  return p;
}

int run_program(
    const std::vector<std::string>& argv, std::string& err,
    const std::function<void(const std::function<bool(const void*, std::size_t)>&)>& feed) {
  int in[2], errp[2];
  if (pipe(in) != 0 || pipe(errp) != 0) throw Error("cannot start " + argv.front());
  const pid_t pid = fork();
  if (pid < 0) throw Error("cannot start " + argv.front());
  if (pid == 0) {
    dup2(in[0], 0);
    dup2(errp[1], 2);
    close(in[1]);
    close(errp[0]);
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    std::fprintf(stderr, "cannot run %s\n", a[0]);
    _exit(127);
  }
  close(in[0]);
  close(errp[1]);
  // The program's standard error, read as it comes (so that it never blocks on a full pipe).
  std::thread reader([&] {
    char buf[512];
    for (ssize_t n; (n = read(errp[0], buf, sizeof buf)) > 0;)
      err.append(buf, static_cast<std::size_t>(n));
  });
  // A program that stops reading must not kill us with SIGPIPE: writes then fail with EPIPE.
  struct sigaction ignore {
  }, before{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &before);
  bool open = true;
  const auto write_all = [&](const void* data, std::size_t size) {
    const char* p = static_cast<const char*>(data);
    while (open && size > 0) {
      const ssize_t n = write(in[1], p, size);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        open = false;
      else
        p += n, size -= static_cast<std::size_t>(n);
    }
    return open;
  };
  if (feed) feed(write_all);
  close(in[1]);
  sigaction(SIGPIPE, &before, nullptr);
  int status = 0;
  waitpid(pid, &status, 0);
  reader.join();
  close(errp[0]);
  while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
  return WIFEXITED(status) ? WEXITSTATUS(status)
                           : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace lightpaint
