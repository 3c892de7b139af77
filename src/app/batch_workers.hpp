// The batch's worker pool: forked processes, each rendering its share of the views and
// reporting one line a view through a pipe (app/batch_command.cpp holds what the lines say).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace volray {

// One line a view, from a worker to the parent: "D item ms", "F item message", and once
// "B backend renderer". Lines stay below PIPE_BUF, so writes from workers do not interleave.
struct Report {
  std::function<void(const std::string&)> send;
  void backend(const std::string& name, const std::string& renderer);
  void done(std::size_t item, double ms);
  void failed(std::size_t item, std::string message);
};

// `work(share, report)` in `jobs` forked workers, worker w taking items w, w + jobs, ...;
// every line they report goes to `receive` in the parent, as it comes. Returns when every
// worker has closed its end of the pipe (exited or died) and has been waited for; a view
// that no line reported is the caller's to count (its worker died).
void runWorkerPool(int jobs, const std::vector<std::size_t>& items,
                   const std::function<void(const std::vector<std::size_t>&, Report&)>& work,
                   const std::function<void(const std::string&)>& receive);

}  // namespace volray
