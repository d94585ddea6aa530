// JobManager::post_override: the operator's feed and rapid overrides, delivered to the stream
// of the job running on a machine as GRBL real-time bytes (docs/api.md, "Overrides").
#include "basso/server/job_manager.h"
#include "machine_runner.h"

namespace basso::server {

Result<void> JobManager::post_override(const std::string& name, StreamCommands::Kind kind) {
  const MachineConfig* m = machine(name);
  if (!m) return fail(ErrorCode::not_found, "no machine '" + name + "'");
  if (m->transport.kind == TransportKind::modbus_tcp ||
      m->transport.kind == TransportKind::modbus_rtu)
    return fail(ErrorCode::unsupported,
                "machine '" + name + "' speaks the Modbus line protocol, which has no overrides");
  std::shared_ptr<StreamCommands> commands;
  {
    std::lock_guard lock(actions_mutex_);  // a runner claims and releases its job under it
    if (auto it = runners_.find(name); it != runners_.end())
      if (auto id = it->second->current_job()) commands = it->second->commands_for(*id);
  }
  if (!commands)
    return fail(ErrorCode::conflict,
                "nothing is streaming on machine '" + name + "': overrides act on a running job");
  commands->post(kind);
  return {};
}

}  // namespace basso::server
