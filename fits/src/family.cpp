// Families of runs; see family.hpp.
#include "gouge/fits/family.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace gouge::fits {

const std::vector<FreeKey>& family_free_keys() {
  static const std::vector<FreeKey> keys{
      {"drive.inertial_number", "swept: I (the effective I at the measured pressure is the abscissa)"},
      {"contact.delta", "swept: Δ (the effective Δ = ⟨p⟩/k_n is the abscissa)"},
      {"drive.phi", "swept under drive.control = \"volume\": φ sets the pressure, hence the effective I and Δ"},
      {"particles.seed", "swept: seed of the random placement (repeated runs)"},
      {"run.threads", "no physics: output is bit-identical for any thread count"},
      {"run.skin", "no physics: Verlet-list skin (neighbour search only)"},
      {"run.strain_transient", "measurement protocol: strain sheared before measuring"},
      {"run.strain_measure", "measurement protocol: strain over which observables are averaged"},
      {"run.sample_every", "measurement protocol: sampling interval"},
      {"measure.*", "what is recorded and how it is binned, not the dynamics"},
      {"prepare.*", "the initial packing only: the measured steady state follows run.strain_transient"},
      {"snapshot.*", "output only: snapshots of the state, read-only (observe/snapshots.hpp)"},
  };
  return keys;
}

namespace {

bool is_free(const std::string& key) {
  for (const auto& f : family_free_keys()) {
    if (f.key == key) return true;
    if (f.key.size() > 2 && f.key.compare(f.key.size() - 2, 2, ".*") == 0 &&
        key.rfind(f.key.substr(0, f.key.size() - 1), 0) == 0)
      return true;
  }
  return false;
}

bool is_scene_key(const std::string& name) { return name.find('.') != std::string::npos; }

std::string short_name(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string exact_text(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

bool mode_unused_key(const RunRecord& run, const std::string& key) {
  const std::string mode = run.string("drive.mode");
  if (key == "drive.control") return mode != "lees-edwards";
  if (key == "drive.barostat_tau") return mode != "lees-edwards" || run.string("drive.control", "pressure") != "pressure";
  if (key == "drive.aspect" || key == "drive.wall_mass") return mode != "walls" && mode != "stress-walls";
  // External noise off (forcing.mode "none", or a file from before the forcing keys) says
  // nothing; each forcing's amplitude and time scale are read only under it (forcing.V and
  // forcing.correlation_time_over_tc under "bulk", forcing.amplitude and forcing.omega under
  // "wall"), so a bulk file from before the wall keys pools with a newer one.
  if (key.rfind("forcing.", 0) == 0) {
    const std::string forcing = run.string("forcing.mode", "none");
    if (key == "forcing.mode") return forcing == "none";
    if (key == "forcing.V" || key == "forcing.correlation_time_over_tc") return forcing != "bulk";
    if (key == "forcing.amplitude" || key == "forcing.omega") return forcing != "wall";
    return forcing == "none";
  }
  // the [stress] schedule (drive.mode = "stress-walls"): files written before it have no such keys
  if (key.rfind("stress.", 0) == 0) return mode != "stress-walls";
  return false;
}

const std::vector<std::pair<std::string, std::string>>& family_implied_keys() {
  // contact.law (issue 13): every run file written before the key existed used the linear law
  static const std::vector<std::pair<std::string, std::string>> keys{{"contact.law", "linear"}};
  return keys;
}

std::vector<std::pair<std::string, std::string>> family_keys(const RunRecord& run) {
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : family_implied_keys()) out[k] = v;  // overwritten below if the file has it
  for (const auto& [k, v] : run.numbers)
    if (is_scene_key(k) && !is_free(k) && !mode_unused_key(run, k)) out[k] = exact_text(v);
  for (const auto& [k, v] : run.strings)
    if (is_scene_key(k) && !is_free(k) && !mode_unused_key(run, k)) out[k] = v;
  return {out.begin(), out.end()};
}

std::vector<Family> group_families(const SweepTable& table, std::vector<std::pair<std::string, std::string>>* left_out) {
  // Every family key seen anywhere in the sweep; a run lacking one gets "(absent)".
  std::set<std::string> all_keys;
  std::vector<const RunRecord*> usable;
  for (const auto& r : table.runs) {
    const double I = r.inertial_number();
    if (!std::isfinite(I) || !(I > 0)) {
      if (left_out) left_out->push_back({r.path.filename().string(), fmt::format("/summary/I = {:g}: the run cannot be placed on any axis", I)});
      continue;
    }
    usable.push_back(&r);
    for (const auto& [k, v] : family_keys(r)) all_keys.insert(k);
  }
  using Key = std::vector<std::pair<std::string, std::string>>;
  std::map<Key, std::vector<const RunRecord*>> groups;
  for (const RunRecord* r : usable) {
    const auto own = family_keys(*r);
    std::map<std::string, std::string> m(own.begin(), own.end());
    Key k;
    for (const auto& name : all_keys) {
      auto it = m.find(name);
      if (it != m.end()) k.emplace_back(name, it->second);
      else if (!mode_unused_key(*r, name)) k.emplace_back(name, "(absent)");
    }
    groups[k].push_back(r);
  }
  // Keys whose value differs between families go into the labels.
  std::map<std::string, std::set<std::string>> values;
  for (const auto& [k, runs] : groups)
    for (const auto& [name, v] : k) values[name].insert(v);
  static const std::set<std::string> base{"particles.n", "contact.mu_p", "contact.restitution", "drive.mode"};
  auto display = [](const RunRecord& r, const std::string& name, const std::string& exact) {
    auto it = r.numbers.find(name);
    return it != r.numbers.end() ? fmt::format("{:g}", it->second) : exact;
  };

  std::vector<Family> out;
  for (auto& [k, runs] : groups) {
    Family f;
    f.key = k;
    const RunRecord& r0 = *runs.front();
    for (const auto& [name, v] : k) f.fixed.emplace_back(name, display(r0, name, v));
    auto it_e = r0.numbers.find("contact.restitution");
    f.N = r0.n_particles();
    f.mu_p = r0.mu_p();
    f.mode = r0.string("drive.mode", "?");
    f.label = fmt::format("N={:g} mu_p={:g} e={} {}", f.N, f.mu_p,
                          it_e == r0.numbers.end() ? std::string("?") : fmt::format("{:g}", it_e->second), f.mode);
    for (const auto& [name, v] : k)
      if (!base.count(name) && values[name].size() > 1) f.label += fmt::format(" {}={}", short_name(name), display(r0, name, v));
    std::sort(runs.begin(), runs.end(), [](const RunRecord* a, const RunRecord* b) { return a->s() < b->s(); });
    f.runs = runs;
    out.push_back(std::move(f));
  }
  // Order: by mode, μ_p, e, N, then the label (stable and readable).
  std::sort(out.begin(), out.end(), [](const Family& a, const Family& b) {
    const double ea = a.runs.front()->numbers.count("contact.restitution") ? a.runs.front()->number("contact.restitution") : -1;
    const double eb = b.runs.front()->numbers.count("contact.restitution") ? b.runs.front()->number("contact.restitution") : -1;
    return std::tie(a.mode, a.mu_p, ea, a.N, a.label) < std::tie(b.mode, b.mu_p, eb, b.N, b.label);
  });
  // Values equal in "{:g}" but not exactly (0.5 and 0.5000001) would give equal labels.
  std::map<std::string, int> seen;
  for (auto& f : out)
    if (const int n = seen[f.label]++; n > 0) f.label += fmt::format(" #{}", n + 1);
  return out;
}

std::string family_key_without(const Family& f, const std::string& scene_key) {
  std::string s;
  for (const auto& [name, v] : f.key)
    if (name != scene_key) s += name + "=" + v + ";";
  return s;
}

std::string label_without_N(const Family& f) {
  const auto sp = f.label.find(' ');
  return f.label.rfind("N=", 0) == 0 && sp != std::string::npos ? f.label.substr(sp + 1) : f.label;
}

}  // namespace gouge::fits
