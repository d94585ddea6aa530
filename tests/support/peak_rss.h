#pragma once
// Peak resident memory of this process (issue 18: "memory stays bounded, report peak RSS"), for
// tests that run a whole bassod in-process: reset the kernel's high-water mark when the daemon
// starts (writing "5" to /proc/self/clear_refs, Linux >= 4.0), read VmHWM from /proc/self/status
// when it stops. The figure covers the daemon and the test's own clients in the same process, so
// it bounds the daemon's from above. It is recorded (gtest XML property peak_rss_kib) and printed,
// never asserted on (docs/reliability.md lists the figures).

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace basso::test {

inline void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

// VmHWM in KiB, 0 when /proc does not say.
inline long peak_rss_kib() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.starts_with("VmHWM:")) return std::stol(line.substr(6));
  return 0;
}

inline void report_peak_rss() {
  const long kib = peak_rss_kib();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  ::testing::Test::RecordProperty("peak_rss_kib", std::to_string(kib));
  std::printf("[peak rss] %s.%s: %.1f MiB\n", info ? info->test_suite_name() : "?",
              info ? info->name() : "?", static_cast<double>(kib) / 1024.0);
}

}  // namespace basso::test
