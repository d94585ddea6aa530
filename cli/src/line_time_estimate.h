#pragma once
// Per-line run-time estimates for the streaming commands' percent and remaining time.

#include "basso/cam/simulate/machine_profile.h"
#include "basso/protocol/stream_program.h"

namespace basso::cli {

// Fills every line's estimated_seconds from cam's planner (GRBL's acceleration model, GRBL
// dialect). Lines the interpreter cannot read get 0 — the controller will say what is wrong.
void estimate_line_times(protocol::StreamProgram& program, const cam::MachineProfile& profile);

}  // namespace basso::cli
