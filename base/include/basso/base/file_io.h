#pragma once
// Whole files, the one way every layer reads and writes them.
//
// read_whole_file: a file into memory with the errors every loader gives (missing, a directory,
// too large before reading a byte, unreadable), each naming the file in Error::file.
//
// write_durably: files that are complete or absent, and on disk before a job transition says they
// exist (issue 18 item 9). Every file the daemon hands out — uploads, program.nc, report.json, the
// relief files, previews, error maps — is written this way: to a temporary name next to it
// (temp_path_for), fsynced, renamed over its final name (atomic on POSIX: a reader sees the old
// file or the new one, never part of one), then the directory is fsynced so the rename itself
// survives a power cut. A failed write removes its temporaries and leaves an existing file as it
// was.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso {

// The bytes of the file at `path`; `what` names it in messages ("G-code file", "tool library").
// file_not_found "<what> does not exist"; file_unreadable "is a directory, not a <what>" or
// "cannot read the <what>"; too_large "<what> is <n> bytes, over the limit of <max> bytes",
// checked by its size before anything is read.
Result<std::string> read_whole_file(
    const std::filesystem::path& path, std::string_view what = "file",
    std::uint64_t max_bytes = std::numeric_limits<std::uint64_t>::max());

// `relief.png` -> `relief.<tag>.png`: same directory and extension, so a writer that picks its
// format or a sidecar's name from the path does the same for the temporary (relief.<tag>.png's
// sidecar is relief.<tag>.json, the temporary of relief.json).
std::filesystem::path temp_path_for(const std::filesystem::path& path, std::string_view tag);

// Fills the temporaries, one per final path, in order.
using TempWriter = std::function<Result<void>(const std::vector<std::filesystem::path>& temps)>;

// `write` must create temps[i] = temp_path_for(paths[i], tag) for every path, with one tag
// ("part-<process>-<n>") no other call of any process uses, so concurrent writers of the same
// file (two GETs of an on-demand artifact, two nodes sharing a data directory) never share a
// temporary; the last rename wins and each is whole (e.g. a heightmap and its sidecar);
// then each is made durable under its final name. io_error names the file on any failure
// (including a temporary the writer did not create); the writer's own error is passed on.
Result<void> write_durably(const std::vector<std::filesystem::path>& paths,
                           const TempWriter& write);

// Writes `bytes` as `path`, durably.
Result<void> write_durably(const std::filesystem::path& path, std::string_view bytes);

}  // namespace basso
