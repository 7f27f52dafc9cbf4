// A task's Box2D world and the memory it lives in. Every reset builds a fresh world (so an
// episode never depends on what the instance simulated before), and a fresh b2World
// takes memory: its block allocator's chunks, the broad-phase tree and buffers, chain
// vertices. Box2D takes all of it through b2Alloc_Default / b2Free_Default, which this
// plugin defines (world_memory.cpp): while a world is being built they are served from the
// task's arena, rewound at the next rebuild, so after the first resets a reset allocates
// nothing. The world is the same bit for bit as one built in fresh heap memory.
#pragma once

#include <box2d/box2d.h>

#include <cstddef>
#include <vector>

namespace pois::box2d_plugin {

// Bump memory in blocks that are kept: rewind() makes all of it free again.
class Arena {
 public:
  Arena() = default;
  Arena(Arena&& other) noexcept;  // the blocks stay where they are: pointers into them hold
  Arena& operator=(Arena&& other) noexcept;
  ~Arena();

  void* allocate(std::size_t bytes);
  void rewind();

 private:
  struct Block {
    std::byte* data;
    std::size_t size;
  };
  std::vector<Block> blocks_;
  std::size_t block_ = 0, used_ = 0;
};

class WorldMemory {
 public:
  // While alive, Box2D's allocations on this thread come from the arena.
  class Building {
   public:
    // Replaces `memory`'s world by a fresh one (gravity (0, -g), sleeping off).
    Building(WorldMemory& memory, double gravity);
    Building(const Building&) = delete;
    Building& operator=(const Building&) = delete;
    ~Building();

   private:
    Arena* previous_;
  };

  WorldMemory() = default;
  // Moving keeps the world where it is, so body and joint pointers into it stay valid.
  WorldMemory(WorldMemory&& other) noexcept;
  WorldMemory& operator=(WorldMemory&& other) noexcept;
  ~WorldMemory();

  // Destroys the current world and makes a fresh one with gravity (0, -g) and sleeping
  // off. Keep the result alive while adding bodies, fixtures and joints.
  [[nodiscard]] Building rebuild(double gravity);

  b2World& operator*() { return *world_; }
  const b2World& operator*() const { return *world_; }
  b2World* operator->() { return world_; }
  const b2World* operator->() const { return world_; }

 private:
  friend class Building;
  void destroy();

  Arena arena_;
  b2World* world_ = nullptr;
};

}  // namespace pois::box2d_plugin
