#include "app/batch_movies.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "app/scene_flags.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/movie.hpp"

namespace fs = std::filesystem;

namespace volray {

namespace {

// The lock that lets one process encode a movie: held on a file in its frames folder, for
// at most 30 minutes of waiting (another shard's encode).
class MovieLock {
 public:
  explicit MovieLock(const Movie& movie) {
    std::string path = movie.framesDir + "/.encoding.lock";
    fd_ = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(path, "cannot make the movie's lock file");
    auto until = std::chrono::steady_clock::now() + std::chrono::minutes(30);
    while (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (std::chrono::steady_clock::now() > until)
        throw Error(movie.path,
                    "another process has encoded it for 30 minutes (its lock: " + path + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ~MovieLock() { close(fd_); }  // closing releases the lock
  MovieLock(const MovieLock&) = delete;
  MovieLock& operator=(const MovieLock&) = delete;

 private:
  int fd_ = -1;
};

// The sidecar: what the movie is (frames, fps, quality) and what each frame shows (the first
// frame's scene, and every frame's camera), from the scenes written beside the frames.
std::string sidecarText(const BatchPlan& plan, const BatchJob& job) {
  const Movie& movie = *job.movie;
  Json cameras = Json::array(), first;
  for (std::size_t k : job.views) {
    Json scene = Scene::readJson(plan.views[k].output + ".json");
    if (first.is_null()) first = scene;
    cameras.push_back(scene.value("camera", Json::object()));
  }
  Json sidecar = {
      {"movie",
       {{"frames", job.views.size()}, {"fps", movie.fps}, {"quality", toString(movie.quality)}}},
      {"scene", first},
      {"cameras", cameras}};
  return sidecar.dump(2) + "\n";
}

// The job's frames all whole (the views' images and scenes, of their scenes' sizes).
std::size_t wholeFrames(const BatchPlan& plan, const BatchJob& job,
                        const std::vector<std::optional<Scene>>& scenes) {
  std::size_t whole = 0;
  for (std::size_t k : job.views)
    if (scenes[k] &&
        imageIsWhole(plan.views[k].output, writtenSize(*scenes[k], plan.views[k].output)))
      ++whole;
  return whole;
}

}  // namespace

bool imageIsWhole(const std::string& output, glm::ivec2 size) {
  if (!fs::exists(output) || !fs::exists(output + ".json")) return false;
  try {
    Image im = readImage(output);
    return (size.x <= 0 || im.width == size.x) && (size.y <= 0 || im.height == size.y);
  } catch (const Error&) {
    return false;
  }
}

bool movieIsWhole(const Movie& movie, std::size_t frames) {
  if (!fs::exists(movie.path) || !fs::exists(movie.path + ".json")) return false;
  try {
    Json sidecar = Scene::readJson(movie.path + ".json");
    return sidecar.at("movie").at("frames").get<std::size_t>() == frames;
  } catch (const std::exception&) {
    return false;
  }
}

void assembleMovies(const BatchPlan& plan, const std::vector<std::optional<Scene>>& scenes,
                    std::FILE* log, const std::function<void(const std::string&)>& fail) {
  for (const BatchJob& job : plan.jobs) {
    if (!job.movie || job.views.empty() || !fs::is_directory(job.movie->framesDir)) continue;
    const Movie& movie = *job.movie;
    try {
      MovieLock lock(movie);
      // Another shard may have encoded it (and removed the frames) while this one waited.
      if (!fs::exists(plan.views[job.views.front()].output) &&
          movieIsWhole(movie, job.views.size()))
        continue;
      std::size_t whole = wholeFrames(plan, job, scenes);
      if (whole < job.views.size()) {
        std::fprintf(log, "movie %s: %zu of %zu frames whole; encoded once the others are\n",
                     movie.path.c_str(), whole, job.views.size());
        continue;
      }
      auto start = std::chrono::steady_clock::now();
      std::string sidecar = sidecarText(plan, job);
      encodeMovie(movie, int(job.views.size()),
                  [&] { writeTextFile(movie.path + ".json", sidecar); });
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(log, "movie %s: %zu frames at %d fps, encoded in %.2f s (%.1f ms a frame)\n",
                   movie.path.c_str(), job.views.size(), movie.fps, s,
                   1000 * s / double(job.views.size()));
      std::error_code ec;
      fs::remove_all(movie.framesDir, ec);
      if (ec)
        std::fprintf(stderr, "volray batch: %s: could not remove the frames: %s\n",
                     movie.framesDir.c_str(), ec.message().c_str());
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  std::fflush(log);
}

}  // namespace volray
