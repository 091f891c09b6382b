#include "imupos/runtime/log.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

// Counts the allocations of this thread while counting is on (the whole test binary uses it).
namespace {
thread_local bool g_counting = false;
std::atomic<int> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  void* p = std::malloc(size != 0 ? size : 1);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }

namespace imupos::runtime {
namespace {

TEST(Log, WritesALineWithoutAllocating) {
  // Log runs on the worker, which allocates nothing per sample: a stale device logged twice a
  // second under load once broke that (integration.WorkerAllocatesNothingPerSampleOnceWarm).
  g_allocations = 0;
  g_counting = true;
  Log(LogLevel::kError, "device %s: stale (no sample for %.1f s)", "hs\n1", 2.5);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(Log, ADeviceIdWithANewlineCannotForgeALine) {
  const std::string id = "hs1\n2026-12-17T00:00:00.000Z error imupos-service: forged";
  const std::string escaped = EscapeControlCharacters(id);
  EXPECT_EQ(escaped.find('\n'), std::string::npos);
  EXPECT_EQ(escaped, "hs1\\n2026-12-17T00:00:00.000Z error imupos-service: forged");
}

TEST(Log, EscapesEveryControlCharacterAndKeepsTheRest) {
  EXPECT_EQ(EscapeControlCharacters(std::string("a\rb\tc\x1b[31md\x7f", 12)),
            "a\\rb\\tc\\x1b[31md\\x7f");
  EXPECT_EQ(EscapeControlCharacters(std::string("x\0y", 3)), "x\\x00y");
  EXPECT_EQ(EscapeControlCharacters("Ger\xc3\xa4t 7"), "Ger\xc3\xa4t 7");  // UTF-8 kept
  EXPECT_EQ(EscapeControlCharacters(""), "");
}

}  // namespace
}  // namespace imupos::runtime
