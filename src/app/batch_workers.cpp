#include "app/batch_workers.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>

#include "core/error.hpp"

namespace volray {

void Report::backend(const std::string& name, const std::string& renderer) {
  send("B " + name + " " + renderer);
}

void Report::done(std::size_t item, double ms) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "D %zu %.1f", item, ms);
  send(buf);
}

void Report::failed(std::size_t item, std::string message) {
  for (char& c : message)
    if (c == '\n') c = ' ';
  if (message.size() > 3000) message.resize(3000);
  send("F " + std::to_string(item) + " " + message);
}

void runWorkerPool(int jobs, const std::vector<std::size_t>& items,
                   const std::function<void(const std::vector<std::size_t>&, Report&)>& work,
                   const std::function<void(const std::string&)>& receive) {
  int fds[2];
  if (pipe(fds) != 0) throw Error("batch", "cannot create a pipe for the workers");
  std::vector<pid_t> workers;
  int n = std::min<int>(jobs, int(items.size()));
  for (int w = 0; w < n; ++w) {
    pid_t pid = fork();
    if (pid < 0) throw Error("batch", "cannot start a worker process");
    if (pid == 0) {
      close(fds[0]);
      std::vector<std::size_t> share;
      for (std::size_t k = std::size_t(w); k < items.size(); k += std::size_t(n))
        share.push_back(items[k]);
      Report report{[&](const std::string& line) {
        std::string l = line + "\n";
        if (write(fds[1], l.data(), l.size()) != ssize_t(l.size())) _exit(3);
      }};
      work(share, report);
      close(fds[1]);
      _exit(0);
    }
    workers.push_back(pid);
  }
  close(fds[1]);
  // Until every worker has closed its end (exited or died): bounded by the workers.
  std::string buffer;
  char chunk[4096];
  for (ssize_t got; (got = read(fds[0], chunk, sizeof chunk)) != 0;) {
    if (got < 0) {
      if (errno == EINTR) continue;
      break;
    }
    buffer.append(chunk, std::size_t(got));
    for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
      receive(buffer.substr(0, nl));
      buffer.erase(0, nl + 1);
    }
  }
  close(fds[0]);
  for (pid_t pid : workers) {
    int status = 0;
    waitpid(pid, &status, 0);
  }
}

}  // namespace volray
