#pragma once
// Storage of the per-particle arrays (State::vx, vy, fx, fy, diameter, ux, uy, xy): a
// std::vector whose allocator starts each array at its own offset within a page.
//
// Why: arrays of more than 128 kB come from mmap, page-aligned plus 16 bytes, so all of them
// start at the same offset modulo 4096 and element k of every array maps to the same L1 set
// (and the same L2 sets). The kick and drift streams eight of them in lockstep — as many as an
// L1 set has ways. Measured before this allocator (N = 20000, one thread): the kick and drift
// took 45 µs per step with the arrays so aligned against 35 µs with them staggered by the heap,
// 1.44e8 against 1.58e8 particle-steps/s for the whole step. Smaller arrays come from the heap,
// 8N + 16 bytes apart: the same sets again whenever N is a multiple of 512. The offset is 64
// bytes plus the array's colour (its role in State) times 512, so the eight arrays fall on
// eight different set groups for any N. A vector keeps its role through copies, moves and
// swaps (the allocator does not propagate); a buffer swapped in keeps the offset it was
// allocated with, which is the same role's for the list build's scratch arrays (they have the
// state's roles). Any allocator can free any buffer: the offset is stored in front of it.

#include <cstddef>
#include <new>
#include <type_traits>
#include <vector>

namespace jamflow::sim {

/// The role of a per-particle array, which sets where in a page it starts.
enum class ArrayColour : int { vx, vy, fx, fy, diameter, ux, uy, xy };

template <class T>
struct StaggeredAllocator {
  using value_type = T;
  // The role stays with the vector (std::allocator_traits' defaults, spelled out): every
  // allocator compares equal, so buffers still move and swap freely between roles.
  using propagate_on_container_copy_assignment = std::false_type;
  using propagate_on_container_move_assignment = std::false_type;
  using propagate_on_container_swap = std::false_type;

  int colour = 0;

  StaggeredAllocator() = default;
  explicit StaggeredAllocator(ArrayColour c) : colour(static_cast<int>(c)) {}
  template <class U>
  StaggeredAllocator(const StaggeredAllocator<U>& other) : colour(other.colour) {}  // NOLINT: rebinding

  static constexpr std::size_t page = 4096;
  /// Below this an array comes from the heap as usual. From 4 kB up the arrays of a N ≥ 512 box
  /// are staggered too: on the heap they sit 8N + 16 bytes apart, the same set for N a multiple
  /// of 512 (whole runs at N = 1024, 2048, 3072: +9–12 % staggered; README "Engine of d3d43fb").
  static constexpr std::size_t small_bytes = 4 * 1024;
  /// Whether a buffer of n elements is staggered (allocate, deallocate and padding_bytes agree).
  static constexpr bool staggered(std::size_t n) noexcept { return n * sizeof(T) >= small_bytes; }

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (!staggered(n)) return static_cast<T*>(::operator new(bytes));
    // 64 bytes in front hold the offset (and keep the array 64-byte aligned).
    const std::size_t offset = 64 + 512 * static_cast<std::size_t>(colour % 8);
    auto* base = static_cast<std::byte*>(::operator new(bytes + offset, std::align_val_t{page}));
    std::byte* start = base + offset;
    *reinterpret_cast<std::size_t*>(start - sizeof(std::size_t)) = offset;
    return reinterpret_cast<T*>(start);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (!staggered(n)) {
      ::operator delete(p);
      return;
    }
    auto* start = reinterpret_cast<std::byte*>(p);
    const std::size_t offset = *reinterpret_cast<const std::size_t*>(start - sizeof(std::size_t));
    ::operator delete(start - offset, std::align_val_t{page});
  }

  /// Bytes in front of the buffer `p` of capacity n (its offset into the page; glibc returns
  /// the alignment's leading pad to the heap, so this is what the staggering costs).
  static std::size_t padding_bytes(const T* p, std::size_t n) noexcept {
    if (p == nullptr || !staggered(n)) return 0;
    return *reinterpret_cast<const std::size_t*>(reinterpret_cast<const std::byte*>(p) - sizeof(std::size_t));
  }

  /// Any allocator frees any buffer (the offset is in front of it): vectors of different
  /// colours can be moved and swapped freely.
  template <class U>
  bool operator==(const StaggeredAllocator<U>&) const noexcept {
    return true;
  }
};

using ParticleArray = std::vector<double, StaggeredAllocator<double>>;

/// Heap bytes a vector holds (its capacity); for a ParticleArray also the offset in front of it.
/// The one count of a run's memory (the build scratch's and bench_engine's).
template <class T, class A>
std::size_t heap_bytes(const std::vector<T, A>& v) {
  return v.capacity() * sizeof(T);
}
inline std::size_t heap_bytes(const ParticleArray& v) {
  return v.capacity() * sizeof(double) + StaggeredAllocator<double>::padding_bytes(v.data(), v.capacity());
}

/// An empty array of the given role.
inline ParticleArray particle_array(ArrayColour c) { return ParticleArray(StaggeredAllocator<double>(c)); }

}  // namespace jamflow::sim
