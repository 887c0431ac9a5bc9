#pragma once
// Families of runs: the runs of a sweep whose physics differs only in the swept variables,
// so that their exponents and collapses may be measured together. Every resolved scene key
// of a run file (root attributes named `section.key`, docs/schema.md) separates families
// unless it is listed in family_free_keys() (the swept variables I, Δ, the seed, and keys
// that change no physics) or the run's drive does not use it (mode_unused_key). So a scene
// key added later separates families by default. N (`particles.n`) separates families too:
// every exponent is measured at fixed N, and χ_c(N) is measured across families that differ
// only in N (family_key_without).
#include <string>
#include <utility>
#include <vector>

#include "gouge/fits/sweep.hpp"

namespace gouge::fits {

struct FreeKey {
  std::string key;   // scene key as in the run file, e.g. "drive.inertial_number"
  std::string why;   // why it does not separate families (shown in docs and the report)
};

// The explicit list of scene keys that never separate families; a `section.*` entry covers
// a whole section.
const std::vector<FreeKey>& family_free_keys();

// True if `key` is a scene key the run's drive does not read (docs/scene.md: drive.control,
// drive.barostat_tau only under lees-edwards — barostat_tau only with control = "pressure" —
// and drive.aspect, drive.wall_mass only under walls; the forcing.* keys only under a forcing,
// forcing.mode = "none" being the same as a file without them, and each forcing's own keys only
// under it: forcing.V, forcing.correlation_time_over_tc under "bulk", forcing.amplitude,
// forcing.omega under "wall"): its default value says nothing.
bool mode_unused_key(const RunRecord& run, const std::string& key);

// Family keys whose absence from a run file has a known meaning, with that value: a file
// written before `contact.law` existed ran the linear law, so it is pooled with files that say
// contact.law = "linear" and kept apart from "hertz" ones (other absent keys: "(absent)").
const std::vector<std::pair<std::string, std::string>>& family_implied_keys();

// The keys of `run` that separate families, with their values as text ("{:.17g}" for numbers,
// so equal text means equal value; strings as they are).
std::vector<std::pair<std::string, std::string>> family_keys(const RunRecord& run);

struct Family {
  std::string label;   // "N=1000 mu_p=0.3 e=0.5 walls", plus every other key that differs
                       // between the families of this sweep ("kt_over_kn=0.3"): unique
  std::vector<std::pair<std::string, std::string>> fixed;  // family_keys() of its runs, values as "{:g}"
  std::vector<std::pair<std::string, std::string>> key;    // family_keys() exactly (for grouping)
  std::vector<const RunRecord*> runs;  // sorted by s
  double N = 0, mu_p = 0;
  std::string mode;
};

// Runs grouped into families, each sorted by s; runs whose effective I is not a positive number
// are left out and listed in `left_out` (file, reason) when given. A key absent from some
// files of the sweep counts as the value "(absent)": files written before a key existed are
// not pooled with files that set it.
std::vector<Family> group_families(const SweepTable& table,
                                   std::vector<std::pair<std::string, std::string>>* left_out = nullptr);

// The family's key without `scene_key` (e.g. "particles.n" for χ_c(N)), as one string.
std::string family_key_without(const Family& f, const std::string& scene_key);
// Its label without N (e.g. "mu_p=0.3 e=0.5 walls").
std::string label_without_N(const Family& f);

}  // namespace gouge::fits
