#include "io/movie.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "core/paths.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

struct ProgramResult {
  int status = -1;     // the exit status; -1: killed by a signal or not started
  std::string output;  // stdout
  std::string errors;  // the last 2 kB of stderr
};

// Runs argv[0] (looked up on PATH) with stdin from /dev/null, reading stdout and stderr
// until both close; killed once `seconds` have passed. Every wait is bounded by that.
ProgramResult runProgram(const std::vector<std::string>& argv, double seconds) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw Error(argv[0], "cannot make a pipe");
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]);
    close(out[1]);
    throw Error(argv[0], "cannot make a pipe");
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    int null = open("/dev/null", O_RDONLY);
    dup2(null, 0);
    dup2(out[1], 1);
    dup2(err[1], 2);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  if (pid < 0) {
    close(out[0]);
    close(err[0]);
    throw Error(argv[0], "cannot start a process");
  }
  ProgramResult result;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open = 2;
  bool killed = false;
  while (open > 0) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    deadline - std::chrono::steady_clock::now())
                    .count();
    if (left <= 0) {
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    if (poll(fds, 2, int(std::min<long long>(left, 1000))) < 0 && errno != EINTR) break;
    for (int n = 0; n < 2; ++n) {
      if (fds[n].fd < 0 || !(fds[n].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      ssize_t got = read(fds[n].fd, buf, sizeof buf);
      if (got <= 0) {
        close(fds[n].fd);
        fds[n].fd = -1;
        --open;
        continue;
      }
      std::string& into = n == 0 ? result.output : result.errors;
      into.append(buf, std::size_t(got));
      if (n == 1 && into.size() > 2048) into.erase(0, into.size() - 2048);
      if (n == 0 && into.size() > (1 << 20)) into.erase(0, into.size() - (1 << 20));
    }
  }
  for (pollfd& f : fds)
    if (f.fd >= 0) close(f.fd);
  int status = 0;
  // The process has closed its outputs (or was killed): the wait ends.
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (killed)
    throw Error(argv[0], "did not finish within " + std::to_string(int(seconds)) + " s (killed)");
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// ffmpeg's last message line, for an error.
std::string lastLine(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::size_t nl = text.find_last_of('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  for (std::size_t at = 0; at <= dirs.size();) {
    std::size_t colon = dirs.find(':', at);
    if (colon == std::string::npos) colon = dirs.size();
    fs::path candidate = fs::path(dirs.substr(at, colon - at)) / program;
    if (!candidate.empty() && access(candidate.c_str(), X_OK) == 0) return true;
    at = colon + 1;
  }
  return false;
}

// The encoder's arguments after the input: codec, pixel format and constant quality.
// x264's CRF 18 is "visually lossless", 23 its default; VP9's CRF scale is 0-63 (31 is
// YouTube's 1080p recommendation). GIF: one palette from every frame's colours, dithered.
std::vector<std::string> codecArgs(const std::string& ext, MovieQuality q) {
  int level = int(q);  // high 0, medium 1, low 2
  // yuv420p needs even sizes: pad by one background row or column where odd.
  const std::string even = "pad=ceil(iw/2)*2:ceil(ih/2)*2";
  if (ext == ".mp4")
    return {"-vf",      even,      "-c:v",      "libx264",
            "-preset",  "medium",  "-crf",      std::to_string(18 + 5 * level),
            "-pix_fmt", "yuv420p", "-movflags", "+faststart",
            "-f",       "mp4"};
  if (ext == ".webm")
    return {
        "-vf",       even, "-c:v",     "libvpx-vp9", "-crf",      std::to_string(24 + 8 * level),
        "-b:v",      "0",  "-pix_fmt", "yuv420p",    "-deadline", "good",
        "-cpu-used", "4",  "-row-mt",  "1",          "-f",        "webm"};
  const char* dither[] = {"sierra2_4a", "bayer:bayer_scale=3", "none"};
  return {
      "-filter_complex",
      std::string("[0:v]split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=") +
          dither[level],
      "-loop",
      "0",
      "-f",
      "gif"};
}

}  // namespace

void requireMovieEncoder(const std::string& who) {
  for (const char* program : {"ffmpeg", "ffprobe"})
    if (!onPath(program))
      throw Error(who, std::string("movies need the ") + program +
                           " program (Debian's ffmpeg package: tools/setup.sh installs it)");
}

int countMovieFrames(const std::string& path) {
  ProgramResult r = runProgram({"ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames",
                                "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", path},
                               600);
  if (r.status != 0) throw Error(path, "ffprobe cannot read the movie: " + lastLine(r.errors));
  char* end = nullptr;
  long n = std::strtol(r.output.c_str(), &end, 10);
  if (end == r.output.c_str() || n < 0)
    throw Error(path, "ffprobe counted no frames (\"" + lastLine(r.output) + "\")");
  return int(n);
}

void encodeMovie(const Movie& movie, int frames, const Alongside& alongside) {
  if (frames < 1) throw Error(movie.path, "a movie needs at least one frame");
  std::string ext = lowerExtension(movie.path);
  writeThroughTemporary(
      movie.path,
      [&](const std::string& temporary) {
        // Bit-exact: no encoder version or time in the file, so a resumed job's movie is
        // byte-identical to an uninterrupted one's.
        std::vector<std::string> argv = {"ffmpeg",
                                         "-nostdin",
                                         "-hide_banner",
                                         "-loglevel",
                                         "error",
                                         "-y",
                                         "-framerate",
                                         std::to_string(movie.fps),
                                         "-start_number",
                                         "0",
                                         "-i",
                                         movie.framesDir + "/%06d.png",
                                         "-frames:v",
                                         std::to_string(frames),
                                         "-fflags",
                                         "+bitexact",
                                         "-flags:v",
                                         "+bitexact",
                                         "-map_metadata",
                                         "-1"};
        for (std::string& a : codecArgs(ext, movie.quality)) argv.push_back(std::move(a));
        argv.push_back(temporary);
        // Bounded: ten minutes, and a second a frame beyond that (VP9 at 4K is slow).
        ProgramResult r = runProgram(argv, 600.0 + frames);
        if (r.status != 0)
          throw Error(movie.path, "ffmpeg could not encode the movie: " + lastLine(r.errors));
      },
      [&](const std::string& temporary) {
        int counted = countMovieFrames(temporary);
        if (counted != frames)
          throw Error(movie.path, "the encoded movie holds " + std::to_string(counted) +
                                      " frames, not " + std::to_string(frames));
        if (alongside) alongside();
      });
}

}  // namespace volray
