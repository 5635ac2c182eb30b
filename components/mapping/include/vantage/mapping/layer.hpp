// Layer<BlockT>: the sparse set of blocks of one map, an open-addressing hash map (linear
// probing, power-of-two capacity, load <= 1/2) from block index to a shared, immutable block.
//
// Each entry carries what the map knows about its block: when it was last modified (the map's
// integration counter), in which copy-on-write epoch it was allocated, and one dirty bit per
// consumer. Blocks are never removed. Copying a Layer copies the table of shared pointers (not the
// blocks): that is how a MapSnapshot is taken.
// Thread safety: a const Layer may be read from any number of threads; mutation needs exclusive
// access.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/mapping/voxel.hpp"

namespace vantage::mapping {

// The consumers that keep a dirty bit per block.
enum class MapConsumer : std::uint8_t { kMesh = 0, kFrontier = 1, kChangeDetection = 2 };
inline constexpr std::uint8_t kAllConsumers = 0x7;
inline constexpr std::uint8_t consumer_bit(MapConsumer c) {
  return static_cast<std::uint8_t>(1u << static_cast<unsigned>(c));
}

template <class BlockT>
class Layer {
 public:
  struct Entry {
    BlockIndex index;
    std::shared_ptr<const BlockT> block;  // null only in empty slots
    std::uint64_t modified_count = 0;     // map's integration counter at the last change
    std::uint64_t epoch = 0;              // copy-on-write epoch in which `block` was allocated
    std::uint8_t dirty = 0;               // one bit per MapConsumer
  };

  Layer() : slots_(16) {}

  std::size_t size() const { return size_; }

  const Entry* find(const BlockIndex& index) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash_index(index) & mask;; i = (i + 1) & mask) {
      const Entry& e = slots_[i];
      if (!e.block) return nullptr;
      if (e.index == index) return &e;
    }
  }
  Entry* find(const BlockIndex& index) {
    return const_cast<Entry*>(static_cast<const Layer*>(this)->find(index));
  }
  const BlockT* block(const BlockIndex& index) const {
    const Entry* e = find(index);
    return e ? e->block.get() : nullptr;
  }

  // Inserts `block` under block->index, or replaces the block of an existing entry. Returns the
  // entry (valid until the next insert). Invalidates entry pointers when it grows.
  Entry& put(std::shared_ptr<const BlockT> block) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    Entry& e = probe(block->index);
    if (!e.block) {
      e.index = block->index;
      ++size_;
    }
    e.block = std::move(block);
    return e;
  }

  // Visits every entry (slot order: deterministic for a given insertion history).
  template <class F>
  void for_each(F&& f) const {
    for (const Entry& e : slots_)
      if (e.block) f(e);
  }
  template <class F>
  void for_each_mutable(F&& f) {
    for (Entry& e : slots_)
      if (e.block) f(e);
  }

  // Bytes of the table itself (not counting the blocks).
  std::size_t table_bytes() const { return slots_.capacity() * sizeof(Entry); }

 private:
  Entry& probe(const BlockIndex& index) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash_index(index) & mask;; i = (i + 1) & mask) {
      Entry& e = slots_[i];
      if (!e.block || e.index == index) return e;
    }
  }
  void grow() {
    std::vector<Entry> old(slots_.size() * 2);
    old.swap(slots_);
    for (Entry& e : old) {
      if (!e.block) continue;
      Entry& dst = probe(e.index);
      dst = std::move(e);
    }
  }

  std::vector<Entry> slots_;
  std::size_t size_ = 0;
};

using TsdfLayer = Layer<TsdfBlock>;

}  // namespace vantage::mapping
