// The acting policy's forward pass allocates nothing. This executable
// counts every malloc (operator new and Eigen both allocate through it) by
// interposing glibc's; a sanitizer brings its own allocator, so there the
// check is skipped.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstddef>
#include <cstdlib>

#include "plots/internal/neural/mlp.h"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define PLOTS_COUNTS_ALLOCATIONS 1
namespace {
std::atomic<long> allocations{0};
}
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
}
#endif

using namespace plots;
using namespace plots::neural;

TEST_CASE("Mlp::forward allocates nothing") {
#ifdef PLOTS_COUNTS_ALLOCATIONS
  Rng rng = make_rng(13, 0);
  Mlp<float> mlp(MlpShape{3, {64, 32}, 6, 0.01}, rng);
  mlp.ensure_slots(40, rng);
  const Slot slots[] = {2, kNoSlot, 39};
  // The counter works: building a vector allocates.
  const long before_vector = allocations.load();
  std::vector<float>* probe = new std::vector<float>(100);
  delete probe;
  CHECK(allocations.load() > before_vector);

  float sum = 0;
  const long before = allocations.load();
  for (int i = 0; i < 1000; ++i) sum += mlp.forward(slots)(i % 6);
  const long during = allocations.load() - before;
  CHECK(during == 0);
  CHECK(std::isfinite(sum));
#else
  WARN("allocation counting needs glibc without a sanitizer; skipped");
#endif
}
