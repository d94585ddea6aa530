// transport "sim": a GrblLink over loopback TCP to an in-process simulated GRBL controller
// (protocol/sim), which runs cam's motion planner at sim_speedup times real time and records the
// lines it executed. transport.faults (config) are the simulator's fault specs (grbl_faults.h),
// applied to every connection: line K of each streamed job.
#include "basso/cam/simulate/machine_profile.h"
#include "basso/protocol/tcp_stream.h"
#include "basso/sim/grbl_simulator.h"
#include "grbl_link.h"

namespace basso::server {

namespace {

class SimLink final : public GrblLink {
 public:
  SimLink(std::string name, std::unique_ptr<sim::GrblSimulator> simulator,
          protocol::HostPort address)
      : GrblLink(std::move(name), [address] { return protocol::connect_tcp(address); }, {}),
        simulator_(std::move(simulator)) {}
  ~SimLink() override { simulator_->stop(); }
  std::vector<std::string> executed_lines() const override { return simulator_->executed_lines(); }
  MachineStatus status() const override {
    MachineStatus s = GrblLink::status();
    s.controller_state = simulator_->stats().controller.state;
    return s;
  }

 private:
  std::unique_ptr<sim::GrblSimulator> simulator_;
};

}  // namespace

Result<std::unique_ptr<MachineLink>> make_sim_link(const MachineConfig& machine) {
  sim::GrblSimulatorOptions options;
  options.link = sim::SimLink::tcp;
  options.tcp_host = "127.0.0.1";
  options.tcp_port = 0;
  options.baud = static_cast<unsigned>(machine.transport.baud);
  options.controller.speed = machine.transport.sim_speedup;
  for (const auto& spec : machine.transport.sim_faults)  // validated by the config already
    if (auto r = sim::apply_fault_spec(spec, options.faults); !r)
      return fail(ErrorCode::invalid_spec, "machine '" + machine.name + "': " + r.error().message);
  if (!machine.time_profile_file.empty()) {
    auto profile = cam::load_machine_profile(machine.time_profile_file);
    if (!profile) return std::unexpected(profile.error());
    // The profile's per-axis limits ($110-$122) and $11, so the sim runs as the estimate plans.
    options.controller.max_rate_mm_per_min = profile->max_rate_mm_per_min[0];
    options.controller.accel_mm_per_s2 = profile->accel_mm_per_s2[0];
    options.controller.axis_max_rate_mm_per_min = profile->max_rate_mm_per_min;
    options.controller.axis_accel_mm_per_s2 = profile->accel_mm_per_s2;
    options.controller.junction_deviation_mm = profile->junction_deviation_mm;
    options.controller.rx_buffer_bytes = profile->rx_buffer_bytes;
  }
  auto simulator = std::make_unique<sim::GrblSimulator>(options);
  if (auto r = simulator->start(); !r) return std::unexpected(r.error());
  auto address = protocol::parse_host_port(simulator->endpoint());
  if (!address) return std::unexpected(address.error());
  return std::make_unique<SimLink>(machine.name, std::move(simulator), *address);
}

}  // namespace basso::server
