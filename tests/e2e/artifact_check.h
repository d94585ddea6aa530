#pragma once
// "Artifacts complete or absent, never truncated" (issue 18, crash safety and full disk) as checks
// a cut-off file fails: a PNG must be its signature and CRC-checked chunks ending with IEND exactly
// at the end of the file (PNG 1.2, sections 5.2-5.4), JSON must parse, a generated program must
// end with its M30 line, a binary STL must be 84 + 50 n bytes for its n triangles. Each check
// returns "" when the file holds, else what is wrong.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace basso::e2e {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// CRC-32 of PNG chunks (ISO 3309, reflected polynomial 0xEDB88320), bit by bit: small files only.
inline std::uint32_t png_crc(std::string_view bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

inline std::uint32_t big_endian32(std::string_view b, std::size_t at) {
  auto u = [&](std::size_t i) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(b[i]));
  };
  return u(at) << 24 | u(at + 1) << 16 | u(at + 2) << 8 | u(at + 3);
}

inline std::string png_problem(std::string_view b) {
  if (b.substr(0, 8) != std::string_view("\x89PNG\r\n\x1a\n", 8)) return "no PNG signature";
  for (std::size_t at = 8;;) {
    if (b.size() - at < 12) return "cut inside a chunk header at byte " + std::to_string(at);
    const std::uint32_t length = big_endian32(b, at);
    if (length > b.size() - at - 12)
      return "chunk at byte " + std::to_string(at) + " runs past the end";
    const std::string_view type_and_data = b.substr(at + 4, 4 + length);
    if (png_crc(type_and_data) != big_endian32(b, at + 8 + length))
      return "bad CRC in chunk at byte " + std::to_string(at);
    at += 12 + length;
    if (type_and_data.substr(0, 4) == "IEND") return at == b.size() ? "" : "bytes after IEND";
  }
}

inline std::string json_problem(std::string_view b) {
  return nlohmann::json::parse(b, nullptr, false).is_discarded() ? "does not parse as JSON" : "";
}

inline std::string generated_program_problem(std::string_view b) {
  if (b.size() < 4 || b.substr(b.size() - 4) != "M30\n") return "does not end with its M30 line";
  return "";
}

inline std::string binary_stl_problem(std::string_view b) {
  if (b.size() < 84) return "shorter than an STL header";
  const std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(b[80])) |
                          static_cast<std::uint32_t>(static_cast<unsigned char>(b[81])) << 8 |
                          static_cast<std::uint32_t>(static_cast<unsigned char>(b[82])) << 16 |
                          static_cast<std::uint32_t>(static_cast<unsigned char>(b[83])) << 24;
  if (b.size() != 84 + 50ull * n) return "size does not match its triangle count";
  return "";
}

// Every file of a job's artifact directory: an artifact name whose content holds, or a write's
// temporary (`*.part.*`, never served) when `temporaries_allowed` (a generation that a kill cut
// short leaves them until the job is regenerated). `program`: the job's G-code input, which
// program.nc must equal byte for byte; empty for generated programs.
inline std::vector<std::string> job_dir_problems(const std::filesystem::path& dir,
                                                 bool temporaries_allowed,
                                                 const std::string& program = {}) {
  std::vector<std::string> problems;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string bytes = slurp(entry.path());
    std::string problem;
    if (name.find(".part") != std::string::npos) {
      if (!temporaries_allowed) problem = "a temporary left in a settled job";
    } else if (name.ends_with(".png")) {  // the artifacts and carved-stock.png (the 3D view's)
      problem = png_problem(bytes);
    } else if (name.ends_with(".json")) {
      problem = json_problem(bytes);
    } else if (name == "program.nc") {
      problem = program.empty() ? generated_program_problem(bytes)
                                : (bytes == program ? "" : "differs from the uploaded program");
    } else if (name == "relief.stl") {
      problem = binary_stl_problem(bytes);
    } else {
      problem = "not an artifact name";
    }
    if (!problem.empty()) problems.push_back(entry.path().string() + ": " + problem);
  }
  return problems;
}

}  // namespace basso::e2e
