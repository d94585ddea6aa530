#include "commands.h"

namespace basso::cli {

// One line per subcommand; each run_* is defined in its own <name>_command.cpp.
int run_version(std::span<const std::string> args);
int run_relief(std::span<const std::string> args);
int run_mesh_info(std::span<const std::string> args);
int run_lines(std::span<const std::string> args);
int run_stream(std::span<const std::string> args);
int run_sim(std::span<const std::string> args);
int run_toolpath(std::span<const std::string> args);
int run_simulate(std::span<const std::string> args);
int run_submit(std::span<const std::string> args);
int run_jobs(std::span<const std::string> args);
int run_job(std::span<const std::string> args);
int run_start(std::span<const std::string> args);
int run_pause(std::span<const std::string> args);
int run_resume(std::span<const std::string> args);
int run_cancel(std::span<const std::string> args);

std::span<const Command> commands() {
  static const Command table[] = {
      {"version", "print the version", run_version},
      {"relief", "picture, depth map or 3D model to relief heightmap, STL and preview", run_relief},
      {"mesh-info", "load a 3D model and report triangles, welding, boundaries, non-manifold edges",
       run_mesh_info},
      {"lines", "picture to line drawing (PNG) and stroke outlines (SVG)", run_lines},
      {"stream", "stream a G-code program to a machine (GRBL serial/TCP, Modbus)", run_stream},
      {"sim", "run a simulated machine controller (GRBL on a pty/TCP, Modbus)", run_sim},
      {"toolpath", "relief heightmap to toolpath and G-code (GRBL, LinuxCNC)", run_toolpath},
      {"simulate", "dry-run a G-code program: carve a stock, run time, gouges, warnings",
       run_simulate},
      {"submit", "send a picture or program to bassod as a job (--follow: progress bar)",
       run_submit},
      {"jobs", "list bassod's jobs", run_jobs},
      {"job", "show one bassod job", run_job},
      {"start", "start streaming a waiting job (the stock is loaded)", run_start},
      {"pause", "feed hold a streaming job", run_pause},
      {"resume", "resume a paused job", run_resume},
      {"cancel", "cancel a job (feed hold, then soft reset while streaming)", run_cancel},
  };
  return table;
}

}  // namespace basso::cli
