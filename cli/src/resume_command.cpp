// `basso resume ID` — POST /api/jobs/ID/resume on bassod.
#include "args.h"

namespace basso::cli {

int run_job_action(const std::string& action,
                   std::span<const std::string> args);  // job_command.cpp

int run_resume(std::span<const std::string> args) { return run_job_action("resume", args); }

}  // namespace basso::cli
