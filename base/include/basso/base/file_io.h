#pragma once
// Artifacts that are complete or absent, and on disk before a job transition says they exist
// (issue 18 item 9). Every file the daemon hands out — uploads, program.nc, report.json, the relief
// files, previews, error maps — is written through write_durably: to a temporary name next to it
// (temp_path_for), fsynced, renamed over its final name (atomic on POSIX: a reader sees the old
// file or the new one, never part of one), then the directory is fsynced so the rename itself
// survives a power cut. A failed write removes its temporaries and leaves an existing file as it
// was.

#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso::server {

// `relief.png` -> `relief.part.png`: same directory and extension, so a writer that picks its
// format or a sidecar's name from the path does the same for the temporary.
std::filesystem::path temp_path_for(const std::filesystem::path& path);

// Fills the temporaries, one per final path, in order.
using TempWriter = std::function<Result<void>(const std::vector<std::filesystem::path>& temps)>;

// `write` must create temp_path_for(p) for every p in `paths` (e.g. a heightmap and its sidecar);
// then each is made durable under its final name. io_error names the file on any failure
// (including a temporary the writer did not create); the writer's own error is passed on.
Result<void> write_durably(const std::vector<std::filesystem::path>& paths,
                           const TempWriter& write);

// Writes `bytes` as `path`, durably.
Result<void> write_durably(const std::filesystem::path& path, std::string_view bytes);

}  // namespace basso::server
