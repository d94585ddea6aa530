#pragma once
// The temporaries a kill during an upload leaves in `uploads/`: store_bytes writes through
// write_durably (base/file_io.h), whose temporary is `<id>.part-<process tag>-<n><ext>` until the
// rename; a SIGKILL or a power cut between the first byte and the rename leaves it there, and no
// later write reuses its name (the tag is new in every process). Issue 18, crash safety.

#include <chrono>
#include <filesystem>

namespace basso::server {

// How old a temporary must be before a node of a shared store (PostgreSQL scale-out: every node's
// data_dir is the same directory) removes it at its start: another node may be writing one now.
// An upload's temporary lives for one write_durably of bytes already in memory (write, fsync,
// rename): seconds even on a slow network file system, so an hour-old one is dead.
inline constexpr std::chrono::minutes shared_store_temporary_age{60};

// Removes the upload temporaries of `uploads_dir` last modified at least `min_age` ago (zero: every
// one, right for a single-node store, whose data directory only this process writes, when it
// starts). Only names with base's temporary marker `.part-` are touched; finished uploads never
// carry it (their names are `<32 hex><ext>`). Returns how many were removed; a file that cannot
// be removed or vanished meanwhile is not counted.
int remove_stale_upload_temporaries(const std::filesystem::path& uploads_dir,
                                    std::chrono::seconds min_age);

}  // namespace basso::server
