#pragma once
// `peglab render`: the rollout player (peglab/experiments/player.hpp) of the same episode
// on every chosen engine, and optionally an animated GIF of it.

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
  /// also an animated GIF of the same episode (commands/render_gif.py, run with
  /// python: matplotlib and pillow); empty: none
  std::string gif;
  std::string python = "/usr/bin/python3";
};

/// Runs the episode on each backend (as `peglab compare` does) and writes the player.
int run_render(const Catalog& catalog, const RenderArgs& args);

}  // namespace peglab
