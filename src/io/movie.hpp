// Movies from numbered frames (CONTRACT §13), by the `ffmpeg` program of Debian's ffmpeg
// package run as a checked subprocess (no shell; bounded in time; its exit status and
// messages read): H.264 in MP4 (yuv420p, which every player plays), VP9 in WebM, a GIF with
// one palette made for the whole movie. Written through a temporary beside the target and
// renamed only once ffprobe counts every frame in it.
#pragma once

#include <string>

#include "core/batch.hpp"
#include "core/file_write.hpp"

namespace volray {

// Throws naming `who` (a flag, a manifest's job) when ffmpeg or ffprobe is not on PATH.
void requireMovieEncoder(const std::string& who);

// Encodes `frames` frames "DIR/000000.png", "DIR/000001.png", ... of `movie.framesDir` into
// movie.path; `alongside` runs once the movie is whole, before its rename.
void encodeMovie(const Movie& movie, int frames, const Alongside& alongside = {});

// The number of video frames ffprobe counts in `path` (decoding every packet).
int countMovieFrames(const std::string& path);

}  // namespace volray
