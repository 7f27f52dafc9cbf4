#include "world_memory.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <utility>

namespace pois::box2d_plugin {

namespace {

thread_local Arena* building = nullptr;

// Every block Box2D gets carries a header saying where it came from, so b2Free_Default
// frees heap blocks and leaves arena blocks to their arena's rewind.
struct alignas(std::max_align_t) Header {
  std::uint64_t from_arena;
};

constexpr std::size_t align_up(std::size_t n) {
  constexpr std::size_t a = alignof(std::max_align_t);
  return (n + a - 1) / a * a;
}

}  // namespace

Arena::Arena(Arena&& other) noexcept
    : blocks_(std::move(other.blocks_)),
      block_(std::exchange(other.block_, 0)),
      used_(std::exchange(other.used_, 0)) {
  other.blocks_.clear();
}

Arena& Arena::operator=(Arena&& other) noexcept {
  if (this != &other) {
    for (const Block& b : blocks_) std::free(b.data);
    blocks_ = std::move(other.blocks_);
    other.blocks_.clear();
    block_ = std::exchange(other.block_, 0);
    used_ = std::exchange(other.used_, 0);
  }
  return *this;
}

Arena::~Arena() {
  for (const Block& b : blocks_) std::free(b.data);
}

void* Arena::allocate(std::size_t bytes) {
  bytes = align_up(bytes);
  while (block_ < blocks_.size()) {
    if (used_ + bytes <= blocks_[block_].size) {
      void* p = blocks_[block_].data + used_;
      used_ += bytes;
      return p;
    }
    ++block_;
    used_ = 0;
  }
  // Only while warming up: later builds take the same sizes in the same order.
  const std::size_t size = std::max<std::size_t>(bytes, std::size_t{64} << 10);
  auto* data = static_cast<std::byte*>(std::malloc(size));
  if (!data) throw std::bad_alloc();
  blocks_.push_back({data, size});
  block_ = blocks_.size() - 1;
  used_ = bytes;
  return data;
}

void Arena::rewind() {
  block_ = 0;
  used_ = 0;
}

WorldMemory::Building::Building(WorldMemory& memory, double gravity) : previous_(building) {
  memory.destroy();
  memory.arena_.rewind();
  building = &memory.arena_;
  void* storage = memory.arena_.allocate(sizeof(b2World));
  memory.world_ = new (storage) b2World(b2Vec2(0.0f, static_cast<float>(-gravity)));
  memory.world_->SetAllowSleeping(false);
}
WorldMemory::Building::~Building() {
  building = previous_;
}

WorldMemory::WorldMemory(WorldMemory&& other) noexcept
    : arena_(std::move(other.arena_)), world_(std::exchange(other.world_, nullptr)) {}

WorldMemory& WorldMemory::operator=(WorldMemory&& other) noexcept {
  if (this != &other) {
    destroy();
    arena_ = std::move(other.arena_);
    world_ = std::exchange(other.world_, nullptr);
  }
  return *this;
}

WorldMemory::~WorldMemory() {
  destroy();
}

void WorldMemory::destroy() {
  if (!world_) return;
  world_->~b2World();  // returns heap blocks; arena blocks wait for the rewind
  world_ = nullptr;
}

WorldMemory::Building WorldMemory::rebuild(double gravity) {
  return Building(*this, gravity);
}

}  // namespace pois::box2d_plugin

// Box2D's allocation hooks (b2_settings.h: "Implement this function to use your own
// memory allocator"). libbox2d calls them through its PLT, and this plugin comes before
// libbox2d in the lookup scope of the library that loads it, so these definitions serve
// every allocation of Box2D in the process where this plugin is loaded.
__attribute__((visibility("default"))) void* b2Alloc_Default(int32 size) {
  using pois::box2d_plugin::Header;
  const std::size_t bytes = sizeof(Header) + static_cast<std::size_t>(size);
  Header* h;
  if (pois::box2d_plugin::building) {
    h = static_cast<Header*>(pois::box2d_plugin::building->allocate(bytes));
    h->from_arena = 1;
  } else {
    h = static_cast<Header*>(std::malloc(bytes));
    if (!h) return nullptr;
    h->from_arena = 0;
  }
  return h + 1;
}

__attribute__((visibility("default"))) void b2Free_Default(void* mem) {
  if (!mem) return;
  auto* h = static_cast<pois::box2d_plugin::Header*>(mem) - 1;
  if (!h->from_arena) std::free(h);
}
