// `basso start ID` — POST /api/jobs/ID/start on bassod.
#include "args.h"

namespace basso::cli {

int run_job_action(const std::string& action,
                   std::span<const std::string> args);  // job_command.cpp

int run_start(std::span<const std::string> args) { return run_job_action("start", args); }

}  // namespace basso::cli
