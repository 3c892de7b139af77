// batch's outputs once rendered: whether an image is whole, and the movies (CONTRACT §13)
// encoded from the frames their job's views rendered.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/batch.hpp"
#include "core/scene.hpp"

namespace volray {

// Whole: the image and the scene beside it exist, the image reads and is of this size (0 on
// an axis: any; a slice view whose size follows its volume).
bool imageIsWhole(const std::string& output, glm::ivec2 size);

// Whether the movie and its sidecar (MOVIE.json) exist and the sidecar counts `frames`.
bool movieIsWhole(const Movie& movie, std::size_t frames);

// Encodes each movie of the plan whose frames are all whole and that is not yet whole
// (with several shards, the one that finds every frame whole; a lock in the frames folder
// lets one of two shards finishing together do it), writes its sidecar with it, and
// removes the frames folder. One line each to `log`; `fail` gets a movie's failure.
void assembleMovies(const BatchPlan& plan, const std::vector<std::optional<Scene>>& scenes,
                    std::FILE* log, const std::function<void(const std::string&)>& fail);

}  // namespace volray
