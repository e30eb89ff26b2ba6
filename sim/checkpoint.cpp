#include "sim/checkpoint.hpp"

#include <stdexcept>

#include "sim/engine.hpp"
#include "sim/hdf5_file.hpp"
#include "sim/neighbour_list.hpp"

namespace jamflow::sim {
namespace {

struct ForeignCheckpoint : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void save_series(hid_t loc, const std::string& name, const Series& s) {
  h5::Handle g = h5::create_group(loc, name);
  h5::write(g.id(), "values", s.values);
  h5::attr(g.id(), "per_entry", s.per_entry);
  h5::attr(g.id(), "pending", s.pending);
  h5::attr(g.id(), "pending_n", s.pending_n);
}

Series load_series(hid_t loc, const std::string& name) {
  h5::Handle g = h5::open_group(loc, name);
  Series s;
  s.values = h5::read_doubles(g.id(), "values");
  s.per_entry = h5::attr_int(g.id(), "per_entry");
  s.pending = h5::attr_double(g.id(), "pending");
  s.pending_n = h5::attr_int(g.id(), "pending_n");
  return s;
}

void fill(hid_t f, const nlohmann::json& parameters, const Checkpoint& c) {
  h5::attr(f, "parameters", parameters.dump());
  h5::attr(f, "engine_version", engine_version());
  const State& s = c.state;
  {
    h5::Handle g = h5::create_group(f, "state");
    h5::attr(g.id(), "N", static_cast<long long>(s.N));
    h5::attr(g.id(), "L", s.L);
    h5::attr(g.id(), "offset", s.offset);
    h5::attr(g.id(), "gamma_dot", s.gamma_dot);
    h5::write(g.id(), "x", s.coordinate(0));  // as two arrays, as before the positions were interleaved
    h5::write(g.id(), "y", s.coordinate(1));
    const std::pair<const char*, const ParticleArray*> arrays[] = {
        {"vx", &s.vx}, {"vy", &s.vy}, {"fx", &s.fx}, {"fy", &s.fy}, {"diameter", &s.diameter}, {"ux", &s.ux}, {"uy", &s.uy}};
    for (const auto& [name, v] : arrays) h5::write(g.id(), name, *v);
    h5::write(g.id(), "id", s.id);
  }
  {
    h5::Handle g = h5::create_group(f, "list");
    // The pairs by particle number, as the file has always held them (the list keeps offsets).
    std::vector<std::int32_t> i(s.list.size()), j(s.list.size());
    for (std::size_t k = 0; k < i.size(); ++k) i[k] = s.list.i(k), j[k] = s.list.j(k);
    h5::write(g.id(), "i", i);
    h5::write(g.id(), "j", j);
    h5::write(g.id(), "in_contact", s.list.contact_flags());
    h5::write(g.id(), "image", s.list.image);
    h5::attr(g.id(), "skin", s.list.skin);
    h5::attr(g.id(), "sigma_max", s.list.sigma_max);
    h5::attr(g.id(), "strain_since_build", s.list.strain_since_build);
    h5::attr(g.id(), "max_drift2", s.list.max_drift2);
    h5::attr(g.id(), "builds", s.list.builds);
    h5::attr(g.id(), "offset_wraps", s.list.offset_wraps);
    h5::attr(g.id(), "interior", static_cast<long long>(s.list.interior));
  }
  {
    const Sampler& m = c.sampler;
    h5::Handle g = h5::create_group(f, "sampler");
    save_series(g.id(), "T", m.T);
    save_series(g.id(), "P", m.P);
    save_series(g.id(), "S", m.S);
    save_series(g.id(), "Z", m.Z);
    save_series(g.id(), "rate", m.rate);
    for (std::size_t b = 0; b < m.profile_sum.size(); ++b) {
      save_series(g.id(), "profile_sum_" + std::to_string(b), m.profile_sum[b]);
      save_series(g.id(), "profile_count_" + std::to_string(b), m.profile_count[b]);
    }
    h5::attr(g.id(), "new_contacts", m.new_contacts);
    h5::attr(g.id(), "virial_evaluations", m.work.virial_evaluations);
    h5::attr(g.id(), "tracked_steps", m.work.tracked_steps);
    h5::attr(g.id(), "profile_samples", m.work.profile_samples);
    h5::attr(g.id(), "snapshot_count", m.work.snapshots);
    h5::attr(g.id(), "kinetic_samples", m.work.kinetic_samples);
    h5::Handle snaps = h5::create_group(g.id(), "snapshots");
    for (std::size_t k = 0; k < m.snapshots.size(); ++k) {
      h5::Handle sg = h5::create_group(snaps.id(), std::to_string(k));
      h5::attr(sg.id(), "strain", m.snapshots[k].strain);
      h5::write(sg.id(), "x", m.snapshots[k].x);
      h5::write(sg.id(), "y", m.snapshots[k].y);
      h5::write(sg.id(), "diameter", m.snapshots[k].diameter);
    }
  }
  {
    h5::Handle g = h5::create_group(f, "clock");
    h5::attr(g.id(), "stage", static_cast<long long>(c.clock.stage));
    h5::attr(g.id(), "sheared_steps", c.clock.sheared_steps);
    h5::attr(g.id(), "sample_steps", c.clock.sample_steps);
    h5::attr(g.id(), "prep_steps", c.clock.prep_steps);
    h5::attr(g.id(), "wall_before", c.clock.wall_before);
    h5::attr(g.id(), "cpu_before", c.clock.cpu_before);
    h5::attr(g.id(), "steps_before", c.clock.steps_before);
    h5::attr(g.id(), "overlap_removal_steps", c.clock.overlap_removal_steps);
    h5::attr(g.id(), "overlap_energy_per_particle", c.clock.overlap_energy_per_particle);
  }
}

Checkpoint read(const std::filesystem::path& path, const nlohmann::json& parameters, const MeasureFlags& flags) {
  h5::Handle f = h5::open_file(path);
  const auto stored = nlohmann::json::parse(h5::attr_string(f.id(), "parameters"));
  if (stored != parameters)
    throw ForeignCheckpoint("checkpoint " + path.string() + " belongs to other parameters: " + stored.dump());
  Checkpoint c{State{}, Sampler(flags), RunClock{}};
  State& s = c.state;
  {
    h5::Handle g = h5::open_group(f.id(), "state");
    s.N = static_cast<int>(h5::attr_int(g.id(), "N"));
    s.L = h5::attr_double(g.id(), "L");
    s.offset = h5::attr_double(g.id(), "offset");
    s.gamma_dot = h5::attr_double(g.id(), "gamma_dot");
    const auto read_particle_array = [&](const char* name) {
      std::vector<double> v = h5::read_doubles(g.id(), name);
      if (static_cast<int>(v.size()) != s.N) throw std::runtime_error(std::string("checkpoint: bad length of ") + name);
      return v;
    };
    const std::vector<double> x = read_particle_array("x"), y = read_particle_array("y");
    const std::pair<const char*, ParticleArray*> arrays[] = {{"vx", &s.vx}, {"vy", &s.vy}, {"fx", &s.fx},
                                                             {"fy", &s.fy}, {"diameter", &s.diameter},
                                                             {"ux", &s.ux}, {"uy", &s.uy}};
    for (const auto& [name, v] : arrays) {
      const std::vector<double> read = read_particle_array(name);
      v->assign(read.begin(), read.end());
    }
    s.set_positions(x, y);
    s.id = h5::read_ints(g.id(), "id");
  }
  {
    h5::Handle g = h5::open_group(f.id(), "list");
    const std::vector<std::int32_t> i = h5::read_ints(g.id(), "i"), j = h5::read_ints(g.id(), "j");
    s.list.in_contact = h5::read_bytes(g.id(), "in_contact");
    s.list.contact_stamp = 1;  // the file holds 0/1 flags
    s.list.image = h5::read_bytes(g.id(), "image");
    s.list.interior = static_cast<std::size_t>(h5::attr_int(g.id(), "interior"));
    if (j.size() != i.size() || s.list.image.size() != i.size() || s.list.in_contact.size() != i.size() ||
        s.list.interior > i.size())
      throw std::runtime_error("checkpoint: inconsistent neighbour list");
    s.list.xy_byte_i.resize(i.size()), s.list.xy_byte_j.resize(i.size());
    for (std::size_t k = 0; k < i.size(); ++k) {
      if (i[k] < 0 || i[k] >= s.N || j[k] < 0 || j[k] >= s.N)
        throw std::runtime_error("checkpoint: neighbour list names a particle beyond N");
      s.list.xy_byte_i[k] = NeighbourList::xy_byte(i[k]), s.list.xy_byte_j[k] = NeighbourList::xy_byte(j[k]);
    }
    s.list.skin = h5::attr_double(g.id(), "skin");
    s.list.sigma_max = h5::attr_double(g.id(), "sigma_max");
    s.list.strain_since_build = h5::attr_double(g.id(), "strain_since_build");
    s.list.max_drift2 = h5::attr_double(g.id(), "max_drift2");
    s.list.builds = h5::attr_int(g.id(), "builds");
    s.list.offset_wraps = h5::attr_int(g.id(), "offset_wraps");
  }
  {
    Sampler& m = c.sampler;
    h5::Handle g = h5::open_group(f.id(), "sampler");
    m.T = load_series(g.id(), "T");
    m.P = load_series(g.id(), "P");
    m.S = load_series(g.id(), "S");
    m.Z = load_series(g.id(), "Z");
    m.rate = load_series(g.id(), "rate");
    for (std::size_t b = 0; b < m.profile_sum.size(); ++b) {
      m.profile_sum[b] = load_series(g.id(), "profile_sum_" + std::to_string(b));
      m.profile_count[b] = load_series(g.id(), "profile_count_" + std::to_string(b));
    }
    m.new_contacts = h5::attr_int(g.id(), "new_contacts");
    m.work.virial_evaluations = h5::attr_int(g.id(), "virial_evaluations");
    m.work.tracked_steps = h5::attr_int(g.id(), "tracked_steps");
    m.work.profile_samples = h5::attr_int(g.id(), "profile_samples");
    m.work.snapshots = h5::attr_int(g.id(), "snapshot_count");
    m.work.kinetic_samples = h5::attr_int(g.id(), "kinetic_samples");
    h5::Handle snaps = h5::open_group(g.id(), "snapshots");
    for (long long k = 0; h5::has_link(snaps.id(), std::to_string(k)); ++k) {
      h5::Handle sg = h5::open_group(snaps.id(), std::to_string(k));
      Snapshot snap;
      snap.strain = h5::attr_double(sg.id(), "strain");
      snap.x = h5::read_doubles(sg.id(), "x");
      snap.y = h5::read_doubles(sg.id(), "y");
      snap.diameter = h5::read_doubles(sg.id(), "diameter");
      m.snapshots.push_back(std::move(snap));
    }
  }
  {
    h5::Handle g = h5::open_group(f.id(), "clock");
    c.clock.stage = static_cast<Stage>(h5::attr_int(g.id(), "stage"));
    c.clock.sheared_steps = h5::attr_int(g.id(), "sheared_steps");
    c.clock.sample_steps = h5::attr_int(g.id(), "sample_steps");
    c.clock.prep_steps = h5::attr_int(g.id(), "prep_steps");
    c.clock.wall_before = h5::attr_double(g.id(), "wall_before");
    // Checkpoints written before CPU time was kept: their sessions counted at their wall time
    // (one thread's CPU time, had nothing else run; an overestimate under load).
    c.clock.cpu_before = h5::has_attr(g.id(), "cpu_before") ? h5::attr_double(g.id(), "cpu_before")
                                                            : c.clock.wall_before * parameters.value("threads", 1);
    c.clock.steps_before = h5::attr_int(g.id(), "steps_before");
    if (h5::has_attr(g.id(), "overlap_removal_steps")) {  // (absent in checkpoints before 2026-12-21)
      c.clock.overlap_removal_steps = h5::attr_int(g.id(), "overlap_removal_steps");
      c.clock.overlap_energy_per_particle = h5::attr_double(g.id(), "overlap_energy_per_particle");
    }
  }
  set_pair_ranges(s);
  return c;
}

}  // namespace

void save_checkpoint(const std::filesystem::path& path, const std::filesystem::path& prev,
                     const nlohmann::json& parameters, const Checkpoint& c) {
  const std::filesystem::path staged = path.parent_path() / (path.filename().string() + ".new");
  h5::write_atomically(staged, [&](hid_t f) { fill(f, parameters, c); });
  if (!prev.empty() && std::filesystem::exists(path)) std::filesystem::rename(path, prev);
  std::filesystem::rename(staged, path);
}

std::optional<Checkpoint> load_checkpoint(const std::filesystem::path& path, const std::filesystem::path& prev,
                                          const nlohmann::json& parameters, const MeasureFlags& flags) {
  for (const auto& p : {path, prev}) {
    if (p.empty() || !std::filesystem::exists(p)) continue;
    try {
      return read(p, parameters, flags);
    } catch (const ForeignCheckpoint& e) {
      throw std::runtime_error(e.what());
    } catch (const std::exception&) {
      // Unreadable (e.g. cut short by a crash of the filesystem): fall back to the previous one.
    }
  }
  return std::nullopt;
}

}  // namespace jamflow::sim
