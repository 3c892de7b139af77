#include "core/file_write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

// The temporaries being written, for the signal handler: fixed slots, since a handler may
// only touch what needs no allocation and no lock.
constexpr int kSlots = 32;
char gTemporary[kSlots][4096];
std::atomic<bool> gUsed[kSlots];

extern "C" void removeTemporariesAndDie(int signal) {
  for (int s = 0; s < kSlots; ++s)
    if (gUsed[s].load()) unlink(gTemporary[s]);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      sigaction(signal, nullptr, &old);
      if (old.sa_handler != SIG_DFL) continue;  // ignored or handled by someone else
      struct sigaction act {};
      act.sa_handler = removeTemporariesAndDie;
      sigemptyset(&act.sa_mask);
      sigaction(signal, &act, nullptr);
    }
    // A write past `ulimit -f` then fails with EFBIG (and is reported) instead of killing
    // the process with SIGXFSZ before it can clean up.
    std::signal(SIGXFSZ, SIG_IGN);
  });
}

// Registers the temporary for the handler while it lives.
class Registered {
 public:
  explicit Registered(const std::string& path) {
    if (path.size() >= sizeof gTemporary[0]) return;
    for (int s = 0; s < kSlots; ++s) {
      bool expected = false;
      if (gUsed[s].load() || !claimed_[s].compare_exchange_strong(expected, true)) continue;
      std::memcpy(gTemporary[s], path.c_str(), path.size() + 1);
      gUsed[s].store(true);
      slot_ = s;
      return;
    }
  }
  ~Registered() {
    if (slot_ < 0) return;
    gUsed[slot_].store(false);
    claimed_[slot_].store(false);
  }
  Registered(const Registered&) = delete;
  Registered& operator=(const Registered&) = delete;

 private:
  static inline std::atomic<bool> claimed_[kSlots];
  int slot_ = -1;
};

std::string errnoText() {
  return std::strerror(errno);
}

// A new, empty, unique file in `dir` named like `name` (same extension), with the mode a
// plain create would give it (mkstemp makes 0600).
std::string makeTemporary(const fs::path& dir, const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  if (name.size() > 7 && name.compare(name.size() - 7, 7, ".nii.gz") == 0) ext = ".nii.gz";
  std::string pattern = (dir / ("." + name + ".part-XXXXXX" + ext)).string();
  int fd = mkstemps(pattern.data(), int(ext.size()));
  if (fd < 0) throw Error(name, "cannot create a file in " + dir.string() + ": " + errnoText());
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
  return pattern;
}

void syncFile(const std::string& path, const std::string& target) {
  int fd = open(path.c_str(), O_RDONLY);
  if (fd < 0 || fsync(fd) != 0) {
    std::string why = errnoText();
    if (fd >= 0) close(fd);
    throw Error(target, "could not flush the file to the disk: " + why);
  }
  if (close(fd) != 0) throw Error(target, "could not close the file: " + errnoText());
}

// Copies a finished temporary into a target that cannot be renamed over (stdout, a pipe).
void copyInto(const std::string& temporary, int out, const std::string& target) {
  int in = open(temporary.c_str(), O_RDONLY);
  if (in < 0) throw Error(target, "cannot read back what was written: " + errnoText());
  char buffer[65536];
  for (;;) {
    ssize_t n = read(in, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      close(in);
      throw Error(target, "cannot read back what was written: " + errnoText());
    }
    for (ssize_t done = 0; done < n;) {
      ssize_t w = write(out, buffer + done, std::size_t(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        std::string why = errnoText();
        close(in);
        throw Error(target, "could not write: " + why);
      }
      done += w;
    }
  }
  close(in);
}

}  // namespace

void writeThroughTemporary(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write,
                           const std::function<void(const std::string& temporary)>& verify) {
  installHandlers();
  fs::path target(path);
  std::error_code ec;
  bool toStdout = path == "-";
  // Through a link to its file; a target that is not a regular file gets the bytes copied.
  for (int hops = 0; !toStdout && hops < 40 && fs::is_symlink(fs::symlink_status(target, ec));
       ++hops) {  // the link's target may not exist yet
    fs::path next = fs::read_symlink(target, ec);
    if (ec) break;
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  bool special = toStdout || (fs::exists(target, ec) && !fs::is_regular_file(target, ec));
  fs::path dir = special ? fs::temp_directory_path() : target.parent_path();
  if (dir.empty()) dir = ".";
  std::string name = toStdout ? "stdout" : target.filename().string();
  std::string temporary = makeTemporary(dir, name);
  Registered registered(temporary);
  try {
    write(temporary);
    if (verify) verify(temporary);
    if (special) {
      int out = toStdout ? STDOUT_FILENO : open(target.c_str(), O_WRONLY);
      if (out < 0) throw Error(path, "cannot be opened for writing: " + errnoText());
      copyInto(temporary, out, path);
      if (!toStdout && close(out) != 0) throw Error(path, "could not close: " + errnoText());
      fs::remove(temporary, ec);
      return;
    }
    syncFile(temporary, path);
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw Error(path, "could not move the file into place: " + ec.message());
  }
}

void writeTextFile(const std::string& path, const std::string& text, const Alongside& alongside) {
  writeThroughTemporary(
      path,
      [&](const std::string& temporary) {
        std::FILE* f = std::fopen(temporary.c_str(), "wb");
        if (!f) throw Error(path, "cannot be written: " + errnoText());
        bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
        int why = ok ? 0 : errno;
        if (std::fflush(f) != 0 && ok) ok = false, why = errno;
        if (std::fclose(f) != 0 && ok) ok = false, why = errno;
        if (!ok) throw Error(path, std::string("could not write: ") + std::strerror(why));
      },
      [&](const std::string&) {
        if (alongside) alongside();
      });
}

namespace {
void writeFrom(const std::vector<Writer>& writers, std::size_t first) {
  if (first < writers.size()) writers[first]([&] { writeFrom(writers, first + 1); });
}
}  // namespace

void writeAll(const std::vector<Writer>& writers) {
  writeFrom(writers, 0);
}

void refuseRepeatedOutputs(const std::vector<std::string>& outputs) {
  std::vector<std::pair<fs::path, std::string>> seen;
  for (const std::string& output : outputs) {
    if (output.empty() || output == "-") continue;
    std::error_code ec;
    fs::path where = fs::weakly_canonical(fs::absolute(output, ec), ec);
    if (ec) where = fs::absolute(output, ec).lexically_normal();
    for (const auto& [path, name] : seen)
      if (path == where)
        throw Error(output, "is named twice as an output (also as " + name +
                                "): the second would replace the first");
    seen.push_back({where, output});
  }
}

void requireRegularFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (path.empty()) throw Error("\"\"", "no such file (the name is empty)");
  if (!fs::exists(path, ec))
    throw Error(path, ec && ec != std::errc::no_such_file_or_directory
                          ? "cannot be read: " + ec.message()
                          : "no such file");
  if (!fs::is_regular_file(path, ec))
    throw Error(
        path, "is not a regular file (a folder, pipe or device); " + what + " is read from a file");
}

void refuseOutputOverInput(const std::string& output, const std::string& input) {
  std::error_code ec;
  if (output == "-" || input.empty()) return;
  if (fs::exists(output, ec) && fs::exists(input, ec) && fs::equivalent(output, input, ec))
    throw Error(output, "is also an input of this command (" + input + "): refusing to replace it");
}

}  // namespace volray
