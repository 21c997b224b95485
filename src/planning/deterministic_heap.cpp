#include "deterministic_heap.hpp"

#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <new>

namespace lightpaint::detail {

namespace {

// 64 GiB of address space, reserved without backing: only what is touched costs memory.
constexpr std::size_t kReserve = std::size_t{64} << 30;
constexpr std::size_t kHeader = 16;        // each block's size, keeping 16-byte alignment
constexpr std::size_t kSmall = 64 * 1024;  // sizes up to this have a free list per 16 bytes
constexpr std::size_t kClasses = kSmall / 16 + 1;

struct FreeBlock {
  FreeBlock* next;
};

// An epoch is one outermost scope: blocks come from its free lists or fresh from the top, so the
// same sequence of allocations gets addresses in the same relative order whatever came before.
// Blocks of earlier epochs that are freed later are dropped; an epoch whose blocks are all freed
// by its end gives its pages back and its addresses to the next one.
struct Arena {
  std::mutex mutex;
  std::atomic<char*> begin{nullptr};  // set once; read without the lock by operator delete
  std::atomic<char*> end{nullptr};
  char* top = nullptr;
  char* epoch = nullptr;  // where the current epoch began
  std::size_t live = 0;   // the current epoch's blocks not yet freed
  int depth = 0;          // open scopes (on any thread)
  FreeBlock* small[kClasses] = {};
  FreeBlock* large[40] = {};  // powers of two from kSmall up (kReserve is 2^36)
};

Arena& arena() {
  static Arena a;  // constructed on first use; blocks may still be freed during exit
  return a;
}

thread_local int t_depth = 0;

bool in_arena(const void* p) {
  Arena& a = arena();
  const char* b = a.begin.load(std::memory_order_acquire);
  return b != nullptr && p >= b && p < a.end.load(std::memory_order_relaxed);
}

std::size_t& block_size(void* user) {
  return *reinterpret_cast<std::size_t*>(static_cast<char*>(user) - kHeader);
}

void clear_free_lists(Arena& a) {
  for (FreeBlock*& head : a.small) head = nullptr;
  for (FreeBlock*& head : a.large) head = nullptr;
}

// Sizes above kSmall are rounded up to a power of two, one free list each.
std::size_t large_class(std::size_t size) {
  std::size_t c = 0;
  while ((kSmall << c) < size) ++c;
  return c;
}

void* arena_allocate(std::size_t n) {
  Arena& a = arena();
  std::size_t size = n == 0 ? 16 : (n + 15) / 16 * 16;  // room for the free-list link
  FreeBlock** head;
  if (size <= kSmall) {
    head = &a.small[size / 16];
  } else {
    const std::size_t c = large_class(size);
    size = kSmall << c;
    head = &a.large[c];
  }
  std::lock_guard<std::mutex> lock(a.mutex);
  if (*head != nullptr) {
    FreeBlock* b = *head;
    *head = b->next;
    ++a.live;
    return b;
  }
  if (static_cast<std::size_t>(a.end.load(std::memory_order_relaxed) - a.top) < size + kHeader)
    return nullptr;
  char* user = a.top + kHeader;
  a.top += size + kHeader;
  block_size(user) = size;
  ++a.live;
  return user;
}

void arena_free(void* p) {
  Arena& a = arena();
  std::lock_guard<std::mutex> lock(a.mutex);
  if (static_cast<char*>(p) < a.epoch || static_cast<char*>(p) >= a.top) return;  // older epoch
  --a.live;
  const std::size_t size = block_size(p);
  FreeBlock*& head = size <= kSmall ? a.small[size / 16] : a.large[large_class(size)];
  FreeBlock* b = static_cast<FreeBlock*>(p);
  b->next = head;
  head = b;
}

void open_scope() {
  Arena& a = arena();
  std::lock_guard<std::mutex> lock(a.mutex);
  if (a.begin.load(std::memory_order_relaxed) == nullptr) {
    void* p = mmap(nullptr, kReserve, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    a.top = a.epoch = static_cast<char*>(p);
    a.end.store(a.top + kReserve, std::memory_order_relaxed);
    a.begin.store(a.top, std::memory_order_release);
  }
  if (a.depth++ == 0) {
    a.epoch = a.top;
    a.live = 0;
    clear_free_lists(a);
  }
}

void close_scope() {
  Arena& a = arena();
  std::lock_guard<std::mutex> lock(a.mutex);
  if (--a.depth > 0 || a.live > 0) return;
  // Every block of the epoch is free: give the pages back and the addresses to the next epoch.
  const auto page = static_cast<std::uintptr_t>(4096);
  const auto from = (reinterpret_cast<std::uintptr_t>(a.epoch) + page - 1) / page * page;
  const auto to = reinterpret_cast<std::uintptr_t>(a.top) / page * page;
  if (to > from) madvise(reinterpret_cast<void*>(from), to - from, MADV_DONTNEED);
  a.top = a.epoch;
  clear_free_lists(a);
}

}  // namespace

DeterministicHeapScope::DeterministicHeapScope() {
  open_scope();
  ++t_depth;
}
DeterministicHeapScope::~DeterministicHeapScope() {
  --t_depth;
  close_scope();
}

void* deterministic_allocate(std::size_t bytes) {
  if (t_depth == 0) return ::operator new(bytes);
  void* p = arena_allocate(bytes);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void deterministic_free(void* p) noexcept {
  if (p == nullptr) return;
  if (in_arena(p))
    arena_free(p);
  else
    ::operator delete(p);
}

}  // namespace lightpaint::detail
