// `basso pause ID` — POST /api/jobs/ID/pause on bassod.
#include "args.h"

namespace basso::cli {

int run_job_action(const std::string& action,
                   std::span<const std::string> args);  // job_command.cpp

int run_pause(std::span<const std::string> args) { return run_job_action("pause", args); }

}  // namespace basso::cli
