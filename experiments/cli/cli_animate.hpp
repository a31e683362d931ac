// `biped animate RUN_DIR`: a run directory (biped simulate --out DIR, or DIR/<controller>/ of
// biped reproduce --out DIR) as an animated walk: one self-contained HTML page (--out FILE.html),
// a GIF or MP4 (--out FILE.gif|.mp4), and the world positions of every joint point and link end
// per sample (--positions FILE.csv); experiments/report/animation_output.hpp does the work.
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

void addAnimateCommand(CLI::App& app);

}  // namespace biped
