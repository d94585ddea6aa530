// `basso cancel ID` — POST /api/jobs/ID/cancel on bassod.
#include "args.h"

namespace basso::cli {

int run_job_action(const std::string& action,
                   std::span<const std::string> args);  // job_command.cpp

int run_cancel(std::span<const std::string> args) { return run_job_action("cancel", args); }

}  // namespace basso::cli
