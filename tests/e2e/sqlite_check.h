#pragma once
// `PRAGMA integrity_check` of a SQLite file, for the crash tests (issue 18).

#include <sqlite3.h>

#include <filesystem>
#include <string>

namespace basso::e2e {

// "ok", or SQLite's list of problems (or why the file would not open). Opened read-write, as the
// daemon's next start would, so a write-ahead log the crash left is read as SQLite recovers it.
inline std::string integrity_check(const std::filesystem::path& db) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    std::string e = h ? sqlite3_errmsg(h) : "cannot open";
    sqlite3_close(h);
    return e;
  }
  std::string out;
  auto collect = [](void* o, int n, char** values, char**) {
    for (int i = 0; i < n; ++i) *static_cast<std::string*>(o) += values[i] ? values[i] : "NULL";
    return 0;
  };
  if (sqlite3_exec(h, "PRAGMA integrity_check", collect, &out, nullptr) != SQLITE_OK)
    out = sqlite3_errmsg(h);
  sqlite3_close(h);
  return out;
}

}  // namespace basso::e2e
