#include "basso/base/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace basso {
namespace {

Error io_error(const std::string& what, const std::filesystem::path& path, int err) {
  return Error{ErrorCode::io_error, what + ": " + std::strerror(err), path.string()};
}

// fsync of a file or directory by path.
Result<void> sync_path(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return std::unexpected(io_error("cannot open to sync", path, errno));
  const int r = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (r != 0) return std::unexpected(io_error("cannot sync to disk", path, err));
  return {};
}

void remove_all(const std::vector<std::filesystem::path>& temps) {
  std::error_code ec;
  for (const auto& t : temps) std::filesystem::remove(t, ec);
}

// "part-<random per process>-<serial>": unique among this process's calls and, with a random
// 64-bit process token, among the processes sharing a data directory.
std::string unique_tag() {
  static const std::uint64_t process = [] {
    std::random_device rd;
    return (std::uint64_t{rd()} << 32) ^ rd() ^ static_cast<std::uint64_t>(::getpid());
  }();
  static std::atomic<std::uint64_t> serial{0};
  char buf[64];
  std::snprintf(buf, sizeof buf, "part-%016llx-%llu", static_cast<unsigned long long>(process),
                static_cast<unsigned long long>(serial.fetch_add(1)));
  return buf;
}

// Below this many free bytes a failed write is put down to a full file system.
constexpr std::uintmax_t nearly_full_bytes = 1 << 20;

// A writer's error as a client should read it: the final name instead of the temporary, and the
// cause when the file system is full (the image and mesh writers say only that writing failed).
// Called before the temporaries are removed, while they still take the space.
Error explained(Error e, const std::vector<std::filesystem::path>& paths,
                const std::vector<std::filesystem::path>& temps) {
  for (std::size_t i = 0; i < temps.size(); ++i)
    if (e.file == temps[i].string()) e.file = paths[i].string();
  if (paths.empty()) return e;
  const std::string full = std::strerror(ENOSPC);
  std::error_code ec;
  const auto dir = paths.front().has_parent_path() ? paths.front().parent_path() : ".";
  const auto space = std::filesystem::space(dir, ec);
  if (!ec && space.available < nearly_full_bytes && e.message.find(full) == std::string::npos)
    e.message += ": " + full + " (" + std::to_string(space.available) +
                 " bytes free on the file system of " + dir.string() + ")";
  return e;
}

}  // namespace

Result<std::string> read_whole_file(const std::filesystem::path& path, std::string_view what,
                                    std::uint64_t max_bytes) {
  const std::string name(what);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    return fail(ErrorCode::file_not_found, name + " does not exist", path.string());
  if (std::filesystem::is_directory(status))
    return fail(ErrorCode::file_unreadable, "is a directory, not a " + name, path.string());
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes)
    return fail(ErrorCode::too_large,
                name + " is " + std::to_string(size) + " bytes, over the limit of " +
                    std::to_string(max_bytes) + " bytes",
                path.string());
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (!in || (text << in.rdbuf(), in.bad()))
    return fail(ErrorCode::file_unreadable, "cannot read the " + name, path.string());
  return std::move(text).str();
}

std::filesystem::path temp_path_for(const std::filesystem::path& path, std::string_view tag) {
  return path.parent_path() /
         (path.stem().string() + "." + std::string(tag) + path.extension().string());
}

Result<void> write_durably(const std::vector<std::filesystem::path>& paths,
                           const TempWriter& write) {
  std::vector<std::filesystem::path> temps;
  temps.reserve(paths.size());
  const std::string tag = unique_tag();
  for (const auto& p : paths) temps.push_back(temp_path_for(p, tag));
  auto fail_with = [&](Error e) -> Result<void> {
    e = explained(std::move(e), paths, temps);
    remove_all(temps);
    return std::unexpected(std::move(e));
  };
  if (auto ok = write(temps); !ok) return fail_with(ok.error());
  for (const auto& t : temps)
    if (auto ok = sync_path(t, false); !ok) return fail_with(ok.error());
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (::rename(temps[i].c_str(), paths[i].c_str()) != 0)
      return fail_with(io_error("cannot rename into place", paths[i], errno));
  std::vector<std::filesystem::path> dirs;
  for (const auto& p : paths) {
    const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    if (std::find(dirs.begin(), dirs.end(), dir) != dirs.end()) continue;
    dirs.push_back(dir);
    if (auto ok = sync_path(dir, true); !ok) return ok;
  }
  return {};
}

Result<void> write_durably(const std::filesystem::path& path, std::string_view bytes) {
  return write_durably(
      {path}, [&](const std::vector<std::filesystem::path>& temps) -> Result<void> {
        const int fd = ::open(temps[0].c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) return std::unexpected(io_error("cannot write", path, errno));
        for (std::size_t done = 0; done < bytes.size();) {
          const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
          if (n < 0 && errno == EINTR) continue;
          if (n <= 0) {
            const int err = n < 0 ? errno : EIO;
            ::close(fd);
            return std::unexpected(io_error("cannot write", path, err));
          }
          done += static_cast<std::size_t>(n);
        }
        if (::close(fd) != 0) return std::unexpected(io_error("cannot write", path, errno));
        return {};
      });
}

}  // namespace basso
