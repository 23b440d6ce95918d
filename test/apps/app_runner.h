#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace ecgrasp::test {

struct AppRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs one of the built apps with a shell argument string.
inline AppRun RunApp(const std::string& app, const std::string& arguments) {
  const std::string command = std::string(ECGRASP_APPS_DIR) + "/" + app + " " + arguments + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string output;
  std::array<char, 4096> buffer;
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) {
    output.append(buffer.data(), n);
  }
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), output};
}

/// A run with what it cost: wall time and peak resident memory of the app's process.
struct MeasuredRun {
  int exit_code = -1;  ///< -1 when killed (time limit) or ended by a signal
  int signal = 0;      ///< the signal that ended it, 0 if it exited
  bool timed_out = false;
  std::string output;  // stdout and stderr
  double seconds = 0.0;
  /// The app's peak resident memory: VmHWM of /proc/<pid>/status, sampled every 2 ms while the
  /// app runs (not wait4's ru_maxrss, which keeps the forked test process's own peak).
  long max_rss_kb = 0;
};

// VmHWM [kB] of a running process once it is `exe` (after exec), 0 otherwise.
inline long PeakRssOf(pid_t pid, const std::string& exe) {
  char target[4096];
  const std::string proc = "/proc/" + std::to_string(pid);
  const ssize_t n = readlink((proc + "/exe").c_str(), target, sizeof target - 1);
  if (n <= 0 || std::string(target, static_cast<std::size_t>(n)) != exe) return 0;
  std::ifstream status(proc + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return 0;
}

/// Runs an app (through /bin/sh -c "exec ...", so the shell's argument splitting applies and
/// the measured process is the app itself), killing it after `limit_s` seconds.
inline MeasuredRun RunAppMeasured(const std::string& app, const std::string& arguments,
                                  double limit_s) {
  MeasuredRun run;
  char out_path[] = "/tmp/ecgrasp_app_output_XXXXXX";
  const int out_fd = mkostemp(out_path, O_CLOEXEC);
  if (out_fd < 0) return run;
  const std::string exe_path = std::string(ECGRASP_APPS_DIR) + "/" + app;
  char real[PATH_MAX];
  const std::string exe = realpath(exe_path.c_str(), real) != nullptr ? real : exe_path;
  const std::string command = "exec " + exe_path + " " + arguments + " </dev/null";
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    close(out_fd);
    unlink(out_path);
    run.output = "fork failed";
    return run;
  }
  if (pid == 0) {
    dup2(out_fd, 1);  // the duplicates stay open across exec
    dup2(out_fd, 2);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out_fd);
  int status = 0;
  while (true) {
    run.max_rss_kb = std::max(run.max_rss_kb, PeakRssOf(pid, exe));  // sampled while alive
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) {
      run.output = "waitpid failed";
      break;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > limit_s && !run.timed_out) {
      run.timed_out = true;
      kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  std::ifstream in(out_path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  run.output += text.str();
  unlink(out_path);
  return run;
}

}  // namespace ecgrasp::test
