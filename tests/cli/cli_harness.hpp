#pragma once
// Runs programs for the end-to-end tests, the real graspcell executable
// (GRASPCELL_EXE) above all: the one way the tests start a process (fork and
// execvp, no shell), wait for it, signal it and read what it printed.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <stdlib.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspcell::testing {

/// A whole file's bytes ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A fresh directory TMPDIR/graspcell_`name`_XXXXXX (mkdtemp); the caller removes it.
inline std::filesystem::path make_temp_dir(const std::string& name) {
  std::string pattern = (std::filesystem::temp_directory_path() / ("graspcell_" + name + "_XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
  return pattern;
}

/// `args` split at white space (there is no shell: no quoting, no redirection).
inline std::vector<std::string> split_args(const std::string& args) {
  std::istringstream in(args);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

/// A started process, waited for once (by running() or wait()).
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& other) noexcept : pid_(other.pid_), status_(other.status_) { other.pid_ = -1; }
  Child& operator=(Child&&) = delete;
  /// Reaps it if it is still running when dropped.
  ~Child() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }

  pid_t pid() const { return pid_; }
  /// Sends `signal` (if it has not been waited for yet).
  void kill(int signal) const {
    if (pid_ > 0 && !status_) ::kill(pid_, signal);
  }
  /// False once it has ended (then wait() returns at once). Does not block.
  bool running() {
    if (status_ || pid_ <= 0) return false;
    int raw = 0;
    if (::waitpid(pid_, &raw, WNOHANG) != pid_) return true;
    status_ = decode(raw);
    return false;
  }
  /// Blocks until it ends: its exit status, or -1 if a signal ended it (or it
  /// never started). `usage`, if given, gets its resource use (ru_maxrss in kB)
  /// when this call is the one that reaps it.
  int wait(struct rusage* usage = nullptr) {
    if (!status_) {
      int raw = 0;
      status_ = pid_ > 0 && ::wait4(pid_, &raw, 0, usage) == pid_ ? decode(raw) : -1;
    }
    return *status_;
  }

 private:
  static int decode(int raw) { return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1; }

  pid_t pid_;
  std::optional<int> status_;
};

/// Starts `argv` (argv[0] is the program, looked up in PATH unless it has a
/// '/'), its stdout and stderr going to the files `out` and `err` (truncated;
/// "/dev/null" discards). A child that cannot redirect or exec exits 127.
inline Child spawn(const std::vector<std::string>& argv, const std::filesystem::path& out,
                   const std::filesystem::path& err) {
  // Everything the child needs is built before fork.
  std::vector<std::string> words = argv;
  std::vector<char*> pointers;
  for (std::string& w : words) pointers.push_back(w.data());
  pointers.push_back(nullptr);
  const std::string out_name = out.string(), err_name = err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(127);
    ::close(o);
    ::close(e);
    ::execvp(pointers[0], pointers.data());
    ::_exit(127);
  }
  return Child(pid);
}

/// Exit status (-1 if killed) and captured output of one run.
struct Result {
  int status = -1;
  std::string out, err;
};

/// Runs `argv` to its end, capturing stdout and stderr through the files
/// `dir`/stdout.txt and `dir`/stderr.txt.
inline Result run(const std::vector<std::string>& argv, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const int status = spawn(argv, out, err).wait();
  return {status, slurp(out), slurp(err)};
}

#ifdef GRASPCELL_EXE
/// `graspcell ARGS` for spawn and run.
inline std::vector<std::string> graspcell_argv(const std::vector<std::string>& args) {
  std::vector<std::string> argv{GRASPCELL_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

/// Starts `graspcell ARGS`, stdout and stderr to the files `out` and `err`.
inline Child spawn_graspcell(const std::vector<std::string>& args, const std::filesystem::path& out,
                             const std::filesystem::path& err) {
  return spawn(graspcell_argv(args), out, err);
}

/// Runs `graspcell ARGS` (split at white space), capturing stdout and stderr
/// through files in `dir`.
inline Result run_graspcell(const std::string& args, const std::filesystem::path& dir) {
  return run(graspcell_argv(split_args(args)), dir);
}
#endif

}  // namespace graspcell::testing
