#pragma once
// Contact forces over the Verlet list (one flat loop over list pairs, branch on contact, or two
// passes where contacts are frequent), with
// the contact virial of eqs. P:ex and S:calc only on sampling steps and the new-contact count
// only when collisions are measured.

#include <cstdint>

#include "sim/contact_law.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

struct PairSums {
  double virial_trace = 0;  ///< Σ_{i<j} r_ij f_ij                 (eq. P:ex)
  double virial_xy = 0;     ///< Σ_{i<j} x_ij y_ij / r_ij f_ij     (eq. S:calc)
  long long contacts = 0;   ///< pairs with r_ij < σ_ij
  long long new_contacts = 0;
  double worst_overlap = 0;  ///< largest δ/σ_ij seen (failure detection)
  int worst_particle = -1;   ///< index (current order) of a particle of that pair

  /// Adds the sums of a later chunk (fixed chunk order: bit-identical for a given count).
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

/// What the chunks of one force evaluation share. Passed in rather than read from the state
/// so that the threads of a step can take it before the step's box update is written back.
struct PairStep {
  ImageTable images;  ///< the images at this step's offset (δ + wraps since the build × L)
  double zeta;
  std::uint8_t stamp;  ///< this evaluation's contact stamp (NeighbourList::in_contact)
  bool virial, track;
  PairPass pass = PairPass::automatic;
};

/// The PairStep of the state as it is (offset, wraps and stamp already advanced).
PairStep pair_step(const State& s, double zeta, bool virial, bool track);
/// The same at a given offset, wraps since the build and stamp (a step's box update not yet
/// written back).
PairStep pair_step(const State& s, double offset, long long wraps, std::uint8_t stamp, double zeta, bool virial,
                   bool track);

/// Adds the forces of chunk c of `chunks` of the list (each segment cut into equal parts) into
/// fx, fy, which the caller has zeroed. Reads s.xy, s.vx, s.vy. With buffers bx, by
/// (split): only the particles that no other chunk touches go to fx, fy (s.fx, s.fy), the
/// shared ones (list.shared) to bx, by. Either way chunk c's sum for each particle is formed
/// alone from zero, so adding the chunks in order gives the same bits.
PairSums pair_forces_chunk(State& s, const PairStep& ps, int c, int chunks, double* fx, double* fy,
                           double* bx = nullptr, double* by = nullptr);

/// The pairs of chunk c of `chunks`: each segment of the list (interior, then image pairs) cut
/// into equal parts. The one cut the pair loop, the force owners and nothing else use.
struct PairChunk {
  std::size_t begin, end, image_begin, image_end;
};
inline PairChunk pair_chunk(const NeighbourList& list, int c, int chunks) {
  const std::size_t n_in = list.interior, n_out = list.i.size() - n_in;
  const auto k = static_cast<std::size_t>(c), m = static_cast<std::size_t>(chunks);
  return {n_in * k / m, n_in * (k + 1) / m, n_in + n_out * k / m, n_in + n_out * (k + 1) / m};
}

/// Adds the force buffers of chunks 1 … chunks−1 into fx, fy for particles [begin, end), in
/// chunk order, and zeroes them for the next evaluation.
void add_thread_buffers(State& s, int chunks, int begin, int end);

inline constexpr std::uint8_t no_owner = 254, shared_owner = 255;

/// Sets list.force_owner and list.shared for the current list cut into `chunks` (≤ 254) as
/// pair_forces_chunk cuts it.
void assign_force_owners(State& s, int chunks);
/// True when they are those of the current list and chunk count.
bool force_owners_current(const State& s, int chunks);

/// Makes the per-thread force buffers of chunks 1 … chunks−1 (chunk 0 adds into s.fx) hold
/// (chunks − 1) N zeros each; they are kept zero between force evaluations.
void reserve_thread_buffers(State& s, int chunks);

}  // namespace jamflow::sim
