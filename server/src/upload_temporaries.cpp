#include "upload_temporaries.h"

#include <string>
#include <vector>

namespace basso::server {

int remove_stale_upload_temporaries(const std::filesystem::path& uploads_dir,
                                    std::chrono::seconds min_age) {
  namespace fs = std::filesystem;
  const auto now = fs::file_time_type::clock::now();
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(uploads_dir, ec)) {
    std::error_code entry_ec;
    if (!e.is_regular_file(entry_ec)) continue;
    if (e.path().filename().string().find(".part-") == std::string::npos) continue;
    const auto modified = e.last_write_time(entry_ec);
    if (entry_ec || now - modified < min_age) continue;
    stale.push_back(e.path());
  }
  int removed = 0;
  for (const auto& p : stale)
    if (fs::remove(p, ec)) ++removed;
  return removed;
}

}  // namespace basso::server
