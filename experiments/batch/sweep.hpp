// Parameter sweeps: a TOML file names a base scenario and axes of scenario keys (alpha, beta,
// controller, controller.K1, gait.steps, seed, ...); the runs are the Cartesian product of the
// axes, each a complete scenario, validated before anything runs. The results of a sweep are JSON
// Lines rows (one per finished run, appended crash-safely) that `biped sweep` resumes and
// `biped sweep merge` joins across shards. File format and examples: docs/experiments.md.
//
// This header only gathers the three parts, which the command line and the tests use together:
//   sweep_file.hpp     reading and expanding a sweep file (loadSweep), shards;
//   sweep_workers.hpp  running it (runSweep: worker threads, crash-safe rows, resume, signals);
//   sweep_results.hpp  reading results files, merging shards (mergeSweepResults).
#pragma once

#include "experiments/batch/sweep_file.hpp"
#include "experiments/batch/sweep_results.hpp"
#include "experiments/batch/sweep_workers.hpp"
