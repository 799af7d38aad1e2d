// McapLog::write() in steady state allocates nothing, chunk closes (write + zstd compression +
// fflush) included: operator new and, for libzstd's C allocations, malloc/calloc/realloc (glibc:
// this executable's definitions interpose libc's for every library) are counted over thousands of
// cycles after the first chunk.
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

extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
}

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = __libc_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace stride::log {
namespace {

class McapLogNoAlloc : public testing::TestWithParam<McapCompression> {};

TEST_P(McapLogNoAlloc, WriteNeverAllocatesAfterTheFirstChunk) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("stride_no_alloc_" + std::to_string(::getpid()) + ".mcap");
  McapWriterOptions o;
  o.chunk_bytes = 65536;
  o.compression = GetParam();
  McapLog log(path.string(), o);
  const std::array<std::string_view, 3> names = {"a", "b", "c"};
  log.begin({names, names});
  CycleRecord rec;
  rec.has_diag = true;
  rec.controller_count = rec.backend_count = 3;
  long cycle = 0;
  auto run = [&](long n) {
    for (long i = 0; i < n; ++i, ++cycle) {
      rec.obs.time_s = 1e-3 * static_cast<double>(cycle);
      log.write(rec);
    }
  };
  run(200);  // first chunks: schemas, channels, index buffers reach their size
  const auto chunks_before = log.writer().chunk_count();
  g_allocations = 0;
  g_counting = true;
  run(5000);
  g_counting = false;
  EXPECT_GT(log.writer().chunk_count(), chunks_before + 100);  // many chunk closes were counted
  EXPECT_EQ(g_allocations.load(), 0);
  log.close();
  if (GetParam() == McapCompression::kZstd) {
    EXPECT_LT(log.writer().stored_records_bytes(), log.writer().records_bytes());
  }
  std::filesystem::remove(path);
}

TEST(McapLogNoAlloc, TheCounterSeesLibraryMallocs) {
  g_counting = true;
  void* p = std::malloc(32);
  g_counting = false;
  std::free(p);
  EXPECT_EQ(g_allocations.exchange(0), 1);
}

INSTANTIATE_TEST_SUITE_P(Compression, McapLogNoAlloc,
                         testing::Values(McapCompression::kZstd, McapCompression::kNone),
                         [](const testing::TestParamInfo<McapCompression>& i) {
                           return i.param == McapCompression::kZstd ? "zstd" : "none";
                         });

}  // namespace
}  // namespace stride::log
