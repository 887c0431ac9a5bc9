// The theory's parameter file: one key table (name, range, meaning) drives parsing,
// validation, writing and the page in docs/theory.md; toml++ parses and serialises.
#include "gouge/theory/io/params_file.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "gouge/support/error.hpp"

namespace gouge::theory::io {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

ParamKey key(std::string name, double lo, double hi, bool lo_open, bool hi_open, std::string meaning) {
  return {std::move(name), lo, hi, lo_open, hi_open, std::move(meaning)};
}

std::string where(const std::string& origin, const toml::node& n) {
  const auto& s = n.source();
  if (!s.begin) return origin;
  return fmt::format("{}:{}", origin, s.begin.line);
}

double number(const std::string& key, const toml::node& n, const std::string& origin) {
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) return *v;
  throw ConfigError(key, fmt::format("expected a number ({})", where(origin, n)));
}

}  // namespace

std::string ParamKey::allowed() const {
  auto end = [](double v) { return std::isinf(v) ? std::string(v < 0 ? "-inf" : "inf") : fmt::format("{:g}", v); };
  return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", end(lo), end(hi), hi_open ? ")" : "]");
}

bool ParamKey::admits(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

const std::vector<ParamKey>& param_keys() {
  static const std::vector<ParamKey> keys{
      key("C_R", 0, inf, true, true, "prefactor of Eq. 4, R = C_R Q L^2 s^2"),
      key("C_L", 0, inf, true, true, "prefactor of Eq. 5, L_T = C_L/chi"),
      key("C_chi", 0, inf, true, true,
          "prefactor of Eq. 8, chi - chi_c = C_chi/2 R^((1+theta_s)/2) (law = hertz: R^(3(1+theta_s)/5))"),
      key("C", 0, inf, true, true, "prefactor of Eq. A.2, chi^2 (chi - chi_c)^(2/(1+theta_s)) = C Q s^2"),
      key("C_ext", 0, inf, true, true, "R_ext = C_ext V^2/Delta^2 (external noise, Eq. 13)"),
      key("C0", 0, inf, true, true,
          "tau = C0 m/eta_N (below Eq. 3; paper: C0 ~ 1e2); recorded only, no solver takes it (C_R absorbs it)"),
      key("Q", 0, inf, true, true, "quality factor sqrt(m k_n/eta_n^2) of the family the prefactors were calibrated on"),
      key("theta_s", -1, 0, true, true, "P(x) ~ x^theta_s near the Coulomb cone"),
      key("chi_c", 0, 1, false, true, "sliding fraction at rest without noise (finite N)"),
      key("mu_c", 0, inf, true, true, "mu_c of Eq. 2"),
      key("c1", 0, inf, false, true, "c1 of Eq. 2 (rate term c1 I)"),
      key("b", 0, inf, true, true, "b of g(chi) = 1 - b chi (or exp(-b chi))"),
      key("I1", 0, inf, true, true, "saturation I1 of the SI's rate term c1 I1/(1 + I1/I)"),
      key("a1", 0, inf, false, true, "a1 of Eq. A.1 (chi(0)^2)"),
      key("a2", 0, inf, false, true, "a2 of Eq. A.1"),
      key("a3", 0, inf, true, true, "a3 of Eq. A.1 (the small-s exponent)"),
      key("a4", 0, inf, false, true, "a4 of Eq. A.1"),
  };
  return keys;
}

const ParamKey* find_param_key(std::string_view name) {
  for (const auto& k : param_keys())
    if (k.name == name) return &k;
  return nullptr;
}

namespace {
const ParamKey& known_key(const std::string& name) {
  const ParamKey* k = find_param_key(name);
  if (k) return *k;
  std::string known;
  for (const auto& kk : param_keys()) known += (known.empty() ? "" : ", ") + kk.name;
  throw ConfigError(name, "unknown parameter (known: " + known + ")");
}

void check_entry(const std::string& name, const ParamEntry& e) {
  const ParamKey* k = &known_key(name);
  if (!k->admits(e.value)) throw ConfigError(name, e.value, k->allowed() + " (finite)");
  if (e.interval) {
    const auto& iv = *e.interval;
    if (!(std::isfinite(iv.lo) && std::isfinite(iv.hi) && iv.lo <= e.value && e.value <= iv.hi))
      throw ConfigError(name + ".interval", fmt::format("[{:g}, {:g}]", iv.lo, iv.hi),
                        fmt::format("finite [lo, hi] with lo <= value = {:g} <= hi", e.value));
  }
  if (!(e.confidence == 0.0 || (e.confidence > 0.0 && e.confidence < 1.0)))
    throw ConfigError(name + ".confidence", e.confidence, "(0, 1), or 0 = not stated");
  if (e.confidence > 0.0 && !e.interval)
    throw ConfigError(name + ".confidence", "a confidence needs an interval");
}
}  // namespace

void ParamsFile::set(const std::string& name, const ParamEntry& e) {
  check_entry(name, e);
  entries[name] = e;
}

std::optional<double> ParamsFile::value(const std::string& name) const {
  const auto it = entries.find(name);
  if (it == entries.end()) return std::nullopt;
  return it->second.value;
}

ParamsFile parse_params(std::string_view text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw IoError(fmt::format("{}: not valid TOML: {} (line {})", origin, e.description(), e.source().begin.line));
  }
  const auto* schema = root.get_as<std::string>("schema");
  if (!schema || schema->get() != params_schema)
    throw IoError(fmt::format("{}: schema must be \"{}\"", origin, params_schema));
  const auto* version = root.get_as<int64_t>("schema_version");
  if (!version || version->get() != params_schema_version)
    throw IoError(fmt::format("{}: schema_version must be {}", origin, params_schema_version));

  ParamsFile f;
  for (const auto& [k, node] : root) {
    const std::string name(k.str());
    if (name == "schema" || name == "schema_version") continue;
    if (name == "provenance") {
      const toml::table* t = node.as_table();
      if (!t) throw ConfigError("provenance", fmt::format("expected a table of strings ({})", where(origin, node)));
      for (const auto& [pk, pn] : *t) {
        const std::string full = "provenance." + std::string(pk.str());
        const auto* s = pn.as_string();
        if (!s) throw ConfigError(full, fmt::format("expected a string ({})", where(origin, pn)));
        f.provenance[std::string(pk.str())] = s->get();
      }
      continue;
    }
    known_key(name);  // "unknown parameter" before looking at the value
    ParamEntry e;
    if (const toml::table* t = node.as_table()) {
      bool has_value = false;
      for (const auto& [ek, en] : *t) {
        const std::string field(ek.str()), full = name + "." + field;
        if (field == "value") {
          e.value = number(full, en, origin);
          has_value = true;
        } else if (field == "interval") {
          const toml::array* a = en.as_array();
          if (!a || a->size() != 2)
            throw ConfigError(full, fmt::format("expected [lo, hi] ({})", where(origin, en)));
          e.interval = ParamInterval{number(full, *a->get(0), origin), number(full, *a->get(1), origin)};
        } else if (field == "confidence") {
          e.confidence = number(full, en, origin);
        } else if (field == "source") {
          const auto* s = en.as_string();
          if (!s) throw ConfigError(full, fmt::format("expected a string ({})", where(origin, en)));
          e.source = s->get();
        } else {
          throw ConfigError(full, "unknown field (allowed: value, interval, confidence, source)");
        }
      }
      if (!has_value) throw ConfigError(name + ".value", fmt::format("missing ({})", where(origin, node)));
    } else {
      e.value = number(name, node, origin);
    }
    f.set(name, e);
  }
  return f;
}

ParamsFile read_params_file(const std::filesystem::path& path) {
  std::ifstream is(path);
  if (!is) throw IoError(fmt::format("cannot read parameter file '{}'", path.string()));
  std::ostringstream ss;
  ss << is.rdbuf();
  return parse_params(ss.str(), path.string());
}

namespace {
// Shortest text that reads back as the same double (fmt's "{}"), kept a TOML float.
std::string toml_number(double v) {
  std::string t = fmt::format("{}", v);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}
// A TOML basic string with toml++'s escaping.
std::string toml_string(const std::string& s) {
  std::ostringstream os;
  os << toml::toml_formatter(toml::value<std::string>(s));
  return os.str();
}
std::string toml_key(const std::string& k) {
  for (char c : k)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return toml_string(k);
  return k;
}
}  // namespace

std::string format_params(const ParamsFile& f) {
  // Written by hand in the key table's order with shortest round-trip numbers (toml++'s
  // serialiser sorts keys and prints 17 digits, 0.94999999999999996 for 0.95); strings are
  // escaped by toml++, and the result is parsed back below, so the writer cannot emit a
  // file the reader refuses.
  for (const auto& [name, e] : f.entries) check_entry(name, e);  // `entries` is public
  std::string out = "# gouge theory parameters (docs/theory.md, \"Parameter files\")\n";
  out += fmt::format("schema = \"{}\"\nschema_version = {}\n", params_schema, params_schema_version);
  for (const auto& k : param_keys()) {
    const auto it = f.entries.find(k.name);
    if (it == f.entries.end()) continue;
    const ParamEntry& e = it->second;
    if (!e.interval && e.source.empty() && e.confidence == 0.0) {
      out += fmt::format("{} = {}\n", k.name, toml_number(e.value));
      continue;
    }
    std::string t = "value = " + toml_number(e.value);
    if (e.interval) t += fmt::format(", interval = [{}, {}]", toml_number(e.interval->lo), toml_number(e.interval->hi));
    if (e.confidence > 0.0) t += ", confidence = " + toml_number(e.confidence);
    if (!e.source.empty()) t += ", source = " + toml_string(e.source);
    out += fmt::format("{} = {{ {} }}\n", k.name, t);
  }
  if (!f.provenance.empty()) {
    out += "\n[provenance]\n";
    for (const auto& [k, v] : f.provenance) {
      if (k.empty()) throw ConfigError("provenance", "empty key");
      out += fmt::format("{} = {}\n", toml_key(k), toml_string(v));
    }
  }
  if (!(parse_params(out, "format_params") == f))
    throw IoError("format_params: the written text does not read back to the same parameters");
  return out;
}

void write_params_file(const std::filesystem::path& path, const ParamsFile& f) {
  const std::string text = format_params(f);
  const std::filesystem::path tmp = path.string() + ".tmp-params";
  try {
    {
      std::ofstream os(tmp);
      if (!os) throw IoError(fmt::format("cannot open '{}' for writing", tmp.string()));
      os << text;
      os.flush();
      if (!os) throw IoError(fmt::format("writing '{}' failed", tmp.string()));
    }
    std::filesystem::rename(tmp, path);
  } catch (const std::filesystem::filesystem_error& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw IoError(fmt::format("cannot write parameter file '{}': {}", path.string(), e.what()));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace gouge::theory::io
