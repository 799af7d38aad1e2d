// McapLog::write() in steady state allocates nothing, chunk closes (write + fflush) included:
// operator new is counted over thousands of cycles after the first chunk.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "log/mcap_log.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace stride::log {
namespace {

TEST(McapLogNoAlloc, WriteNeverAllocatesAfterTheFirstChunk) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("stride_no_alloc_" + std::to_string(::getpid()) + ".mcap");
  McapWriterOptions o;
  o.chunk_bytes = 65536;
  McapLog log(path.string(), o);
  Observation obs;
  JointCommand cmd;
  ControllerState st;
  Diagnostics diag;
  long cycle = 0;
  auto run = [&](long n) {
    for (long i = 0; i < n; ++i, ++cycle) {
      obs.time_s = 1e-3 * static_cast<double>(cycle);
      log.write(obs, cmd, st, &diag);
    }
  };
  run(200);  // first chunks: schemas, channels, index buffers reach their size
  const auto chunks_before = log.writer().chunk_count();
  g_counting = true;
  run(5000);
  g_counting = false;
  EXPECT_GT(log.writer().chunk_count(), chunks_before + 100);  // many chunk closes were counted
  EXPECT_EQ(g_allocations.load(), 0);
  log.close();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace stride::log
