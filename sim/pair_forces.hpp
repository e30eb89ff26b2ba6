#pragma once
// Contact forces over the Verlet list (one flat loop over list pairs, branch on contact, or two
// passes where contacts are frequent), with
// the contact virial of eqs. P:ex and S:calc only on sampling steps and the new-contact count
// only when collisions are measured.

#include <cstdint>
#include <utility>
#include <vector>

#include "sim/contact_law.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/state.hpp"
#include "sim/thread_split.hpp"

namespace jamflow::sim {

struct PairSums {
  double virial_trace = 0;  ///< Σ_{i<j} r_ij f_ij                 (eq. P:ex)
  double virial_xy = 0;     ///< Σ_{i<j} x_ij y_ij / r_ij f_ij     (eq. S:calc)
  long long contacts = 0;   ///< pairs with r_ij < σ_ij
  long long new_contacts = 0;
  double worst_overlap = 0;  ///< largest δ/σ_ij seen (failure detection)
  int worst_particle = -1;   ///< index (current order) of a particle of that pair

  /// Adds the sums of a later thread (fixed order: bit-identical for a given thread count).
  void add(const PairSums& p) {
    virial_trace += p.virial_trace;
    virial_xy += p.virial_xy;
    contacts += p.contacts;
    new_contacts += p.new_contacts;
    if (p.worst_overlap > worst_overlap) worst_overlap = p.worst_overlap, worst_particle = p.worst_particle;
  }
};

/// How the pair loop walks a block of pairs (sim/pair_loop.hpp). Every way gives the same bits;
/// automatic picks per block for speed, the others are for tests.
enum class PairPass : std::uint8_t {
  automatic,  ///< as the previous block's share of contacts says
  one,        ///< distance test and contact in one pass, a branch on contact
  two,        ///< the distance tests first (contacts' offsets kept without a branch), then the contacts
};

/// Sets s.fx, s.fy to the contact forces at the current positions and velocities.
/// Virial: accumulate the virial and count contacts. Track: maintain list.in_contact and count
/// contacts that began since the last call.
PairSums compute_pair_forces(State& s, const SpringDashpot& law, bool virial, bool track,
                             PairPass pass = PairPass::automatic);

// The pieces the integrator's single parallel region is made of (internal to sim/).

/// What the threads of one force evaluation share. Passed in rather than read from the state
/// so that the threads of a step can take it before the step's box update is written back.
struct PairStep {
  ImageTable images;  ///< the images at this step's offset (δ + wraps since the build × L)
  double zeta;
  std::uint8_t stamp;  ///< this evaluation's contact stamp (NeighbourList::in_contact)
  bool virial, track;
  PairPass pass = PairPass::automatic;
  /// Sampling steps (virial): where the pair loop adds each pair's virial, by the segment of
  /// its i (thread_split.hpp), two values per segment (trace, xy); fold_segment_virial sums them.
  double* segment_virial = nullptr;
};

/// The PairStep of the state as it is (offset, wraps and stamp already advanced).
PairStep pair_step(const State& s, double zeta, bool virial, bool track);
/// The same at a given offset, wraps since the build and stamp (a step's box update not yet
/// written back).
PairStep pair_step(const State& s, double offset, long long wraps, std::uint8_t stamp, double zeta, bool virial,
                   bool track);

/// Whose forces an owner-computes evaluation adds (pair_forces_owned): particles [lo, lo + count).
struct OwnedRange {
  std::uint32_t lo = 0, count = 0;
  bool has(std::size_t p) const { return static_cast<std::uint32_t>(p) - lo < count; }  // (wraps below lo)
};

/// Thread t's particles [first, second): list.split, as assign_thread_pairs left it.
inline std::pair<int, int> thread_particles(const State& s, int t) { return {s.list.split[t], s.list.split[t + 1]}; }

/// Sets list.incoming and list.own for the current list, `threads` and list.split (made the
/// equal split first when it is not one of `threads`; one pass over the interior pairs; the
/// threaded evaluations call it after each build).
void assign_thread_pairs(State& s, int threads);
/// True when they are those of the current list and thread count.
bool thread_pairs_current(const State& s, int threads);

/// Thread t's part of a threaded evaluation (owner computes): the forces on its own particles
/// only, into s.fx, s.fy (which the caller has zeroed for them), from every pair touching one
/// of them — its interior pairs, the earlier ones whose j is its own (list.incoming), and the
/// image pairs — in list order, so each particle's force is summed in the order and with the
/// bits of the serial loop, whatever the thread count and split. A pair's virial (into the
/// segment of its i, which the thread zeroes first: its own), contact count, stamp and overlap
/// are taken by the thread owning its i (once); the caller folds the segments
/// (summed_in_thread_order). Reads s.xy, s.vx, s.vy.
PairSums pair_forces_owned(State& s, const PairStep& ps, int t);
/// The serial evaluation: every pair into s.fx, s.fy (the virial folded from its segments).
PairSums pair_forces_all(State& s, const PairStep& ps);

/// The calling thread's virial segments for N particles (2 per segment), kept between calls;
/// a threaded evaluation takes the leader's and hands it to the team in PairStep.
double* kept_segment_virial(int n);
/// Sets sums' virial to the segments' values summed in segment order: the same bits whichever
/// threads filled which segments.
void fold_segment_virial(const double* segment_virial, int n, PairSums& sums);

/// The threads' parts of one evaluation (part_of(parts[t])) added in thread order, the virial
/// folded from the segments when there are any (the same bits for any thread count and split).
template <class Parts, class PartOf>
PairSums summed_in_thread_order(const Parts& parts, PartOf part_of, const double* segment_virial, int n) {
  PairSums sums = part_of(parts.front());
  for (std::size_t t = 1; t < parts.size(); ++t) sums.add(part_of(parts[t]));
  if (segment_virial) fold_segment_virial(segment_virial, n, sums);
  return sums;
}

}  // namespace jamflow::sim
