#include "sim/result_file.hpp"

#include <stdexcept>

#include "sim/engine.hpp"
#include "sim/hdf5_file.hpp"
#include "sim/lees_edwards_box.hpp"

namespace jamflow::sim {

void write_result(const std::filesystem::path& path, const nlohmann::json& parameters, const nlohmann::json& summary,
                  const State& s, const Sampler& sampler, double sample_interval) {
  h5::write_atomically(path, [&](hid_t f) {
    h5::attr(f, "parameters", parameters.dump());
    h5::attr(f, "summary", summary.dump());
    h5::attr(f, "engine_version", engine_version());
    h5::attr(f, "L", s.L);
    {
      h5::Handle g = h5::create_group(f, "series");
      // Each entry pools per_entry consecutive samples taken sample_interval apart.
      h5::attr(g.id(), "sample_interval", sample_interval);
      const std::pair<const char*, const Series*> series[] = {
          {"T", &sampler.T}, {"P", &sampler.P}, {"S", &sampler.S}, {"Z", &sampler.Z}, {"collision_rate", &sampler.rate}};
      for (const auto& [name, ser] : series) {
        if (ser->values.empty()) continue;
        h5::write(g.id(), name, ser->values);
        h5::attr(g.id(), std::string(name) + "_per_entry", ser->per_entry);
      }
    }
    {
      h5::Handle g = h5::create_group(f, "final_state");
      h5::attr(g.id(), "L", s.L);
      h5::attr(g.id(), "offset", s.offset);
      h5::attr(g.id(), "gamma_dot", s.gamma_dot);
      std::vector<double> x(s.N), y(s.N), vx(s.N), vy(s.N), d(s.N);
      for (int k = 0; k < s.N; ++k) {
        const int o = s.id[k];
        const BoxedParticle q = boxed(s, k);  // inside the box, v_x of the boxed image
        x[o] = q.x, y[o] = q.y, vx[o] = q.vx, vy[o] = s.vy[k], d[o] = s.diameter[k];
      }
      h5::write(g.id(), "x", x);
      h5::write(g.id(), "y", y);
      h5::write(g.id(), "vx", vx);
      h5::write(g.id(), "vy", vy);
      h5::write(g.id(), "diameter", d);
    }
    if (sampler.flags.profile) {
      const VelocityProfile v = sampler.profile(s.L);
      h5::Handle g = h5::create_group(f, "profile");
      h5::write(g.id(), "y", v.y);
      h5::write(g.id(), "u", v.u);
      h5::write(g.id(), "u_err", v.u_err);
    }
    h5::Handle snaps = h5::create_group(f, "snapshots");
    for (std::size_t k = 0; k < sampler.snapshots.size(); ++k) {
      h5::Handle sg = h5::create_group(snaps.id(), std::to_string(k));
      h5::attr(sg.id(), "strain", sampler.snapshots[k].strain);
      h5::write(sg.id(), "x", sampler.snapshots[k].x);
      h5::write(sg.id(), "y", sampler.snapshots[k].y);
      h5::write(sg.id(), "diameter", sampler.snapshots[k].diameter);
    }
  });
}

FinalState read_final_state(const std::filesystem::path& path) {
  h5::Handle f = h5::open_file(path);
  h5::Handle g = h5::open_group(f.id(), "final_state");
  FinalState s;
  s.L = h5::attr_double(g.id(), "L");
  s.offset = h5::attr_double(g.id(), "offset");
  s.gamma_dot = h5::attr_double(g.id(), "gamma_dot");
  s.x = h5::read_doubles(g.id(), "x");
  s.y = h5::read_doubles(g.id(), "y");
  s.vx = h5::read_doubles(g.id(), "vx");
  s.vy = h5::read_doubles(g.id(), "vy");
  s.diameter = h5::read_doubles(g.id(), "diameter");
  return s;
}

ResultData read_result(const std::filesystem::path& result_h5) {
  try {
    h5::Handle f = h5::open_file(result_h5);
    ResultData r;
    r.parameters = nlohmann::json::parse(h5::attr_string(f.id(), "parameters"));
    r.L = h5::attr_double(f.id(), "L");
    if (h5::has_link(f.id(), "profile")) {
      h5::Handle g = h5::open_group(f.id(), "profile");
      r.profile = VelocityProfile{h5::read_doubles(g.id(), "y"), h5::read_doubles(g.id(), "u"),
                                  h5::read_doubles(g.id(), "u_err")};
    }
    if (h5::has_link(f.id(), "snapshots")) {
      h5::Handle snaps = h5::open_group(f.id(), "snapshots");
      for (int k = 0; h5::has_link(snaps.id(), std::to_string(k)); ++k) {
        h5::Handle sg = h5::open_group(snaps.id(), std::to_string(k));
        r.snapshots.push_back({h5::attr_double(sg.id(), "strain"), h5::read_doubles(sg.id(), "x"),
                               h5::read_doubles(sg.id(), "y"), h5::read_doubles(sg.id(), "diameter")});
      }
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(result_h5.string() + ": bad parameters attribute: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(result_h5.string() + ": " + e.what());
  }
}

}  // namespace jamflow::sim
