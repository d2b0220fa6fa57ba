#pragma once
// friction_sweep: a suite study of the example plugin, to show that a plugin adds a study
// like a built-in one (peglab/study/study.hpp). Every policy the suite's learning groups
// learned is run again, noise-free on its own engine, with the task's friction
// coefficients multiplied by each scale:
//
//   [friction_sweep]
//   scales = [0.5, 1.0, 2.0]                     # default [0.5, 0.75, 1, 1.5, 2]
//   params = ["peg_friction", "wall_friction"]   # default: the task's *friction* parameters
//   groups = ["dmp"]                             # default: every learning group
//
// Table friction_sweep, csv/friction_sweep.csv and friction_sweep_summary.csv (successes
// per scale with the Wilson 95% interval), a report part with one claim per group, engine
// and learner, and a figure drawn by friction_sweep_figures.py (installed beside the
// plugin's library, where peglab looks for a plugin's figure module).

#include "peglab/plugin/study_entry.hpp"

namespace peglab_example {

peglab::StudyEntry friction_sweep_study();

}  // namespace peglab_example
