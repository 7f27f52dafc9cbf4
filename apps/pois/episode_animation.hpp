// `pois eval --render`: one episode as an animated SVG that plays in a browser without
// scripts. Each frame is a group shown for its share of the episode by a discrete SMIL
// <animate> of `visibility` (keyTimes = the frame's start / the duration), so the file
// is also a valid still picture of its first frame where animation is off. --frame K and
// --filmstrip N draw stills instead (one step, or N steps side by side), for a paper, a
// PNG or a terminal image viewer, none of which plays the animation.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include <pois/render.hpp>

namespace pois::app {

struct EpisodeRecording {
  std::string title;
  // Per recorded step (0: after reset, k: after step k), as many as steps + 1.
  std::vector<Scene> scenes;     // empty: the task does not draw itself
  Eigen::MatrixXd observations;  // observation_dim x (steps + 1)
  std::vector<double> returns;   // undiscounted return so far
  double time_step = 0.0;        // simulated seconds per step (0: unknown)
};

// At most this many frames: longer episodes show every k-th step (and the last).
inline constexpr std::size_t max_animation_frames = 500;
// At most this many stills in a filmstrip (--filmstrip): wider strips are not readable.
inline constexpr std::size_t max_filmstrip_frames = 32;
// The still seconds after the last frame before the animation starts again.
inline constexpr double animation_pause_s = 1.0;

// The task's own drawing when `recording.scenes` is filled, else a plot of every
// observation against time with a moving cursor.
std::string animated_svg(const EpisodeRecording& recording);

// Recorded step `step` (0: after reset, k: after step k; below recording.returns.size()) as
// a still picture: the animation's frame of that step, without the animation.
std::string still_svg(const EpisodeRecording& recording, std::size_t step);

// The `frames` recorded steps a filmstrip shows: evenly spaced from the first to the last,
// rounded; distinct when frames <= recorded.
std::vector<std::size_t> filmstrip_steps(std::size_t recorded, std::size_t frames);

// Those steps' stills side by side in one row, left to right.
std::string filmstrip_svg(const EpisodeRecording& recording, std::size_t frames);

}  // namespace pois::app
