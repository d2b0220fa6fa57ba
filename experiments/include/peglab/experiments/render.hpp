#pragma once
// `peglab render`: one self-contained HTML page (inline script, a 2-D canvas, no network)
// that plays the same episode on every chosen engine side by side, with play/pause, a
// scrubber, the step and time, and the contact points and normals of each control step.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct RenderArgs {
  std::string task = "peg_insertion";
  std::vector<std::string> backends;  ///< empty: every built backend
  std::string policy = "pd";
  std::vector<std::string> sets;
  std::string out = "rollout.html";
  std::uint64_t seed = 0;
  /// also an animated GIF of the same episode (experiments/plots/render_gif.py, run with
  /// python: matplotlib and pillow); empty: none
  std::string gif;
  std::string python = "/usr/bin/python3";
};

/// Runs the episode on each backend (as `peglab compare` does) and writes the player.
int run_render(const Catalog& catalog, const RenderArgs& args);

}  // namespace peglab
