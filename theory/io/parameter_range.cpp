#include "gouge/theory/io/parameter_range.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "gouge/support/error.hpp"

namespace gouge::theory::io {
namespace {

double parse_number(const std::string& key, const std::string& text, const std::string& whole) {
  if (text.empty()) throw ConfigError(key, "'" + whole + "': empty number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw ConfigError(key, "'" + whole + "': '" + text + "' is not a finite number");
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t k = s.find(sep, start);
    out.push_back(s.substr(start, k == std::string::npos ? std::string::npos : k - start));
    if (k == std::string::npos) break;
    start = k + 1;
  }
  return out;
}

}  // namespace

std::vector<double> parse_range(const std::string& key, const std::string& text) {
  if (text.empty()) throw ConfigError(key, "empty value; expected a number, a list a,b,c or a range lo:hi:Nlog|Nlin");
  if (text.find(':') == std::string::npos) {
    std::vector<double> out;
    for (const std::string& item : split(text, ',')) out.push_back(parse_number(key, item, text));
    return out;
  }
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 3) throw ConfigError(key, "'" + text + "': expected lo:hi:N, lo:hi:Nlog or lo:hi:Nlin");
  const double lo = parse_number(key, parts[0], text), hi = parse_number(key, parts[1], text);
  std::string count = parts[2];
  bool log_spacing = false;
  if (count.size() > 3 && count.compare(count.size() - 3, 3, "log") == 0) {
    log_spacing = true;
    count.resize(count.size() - 3);
  } else if (count.size() > 3 && count.compare(count.size() - 3, 3, "lin") == 0) {
    count.resize(count.size() - 3);
  }
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(count.c_str(), &end, 10);
  if (count.empty() || end != count.c_str() + count.size() || errno == ERANGE)
    throw ConfigError(key, "'" + text + "': '" + parts[2] + "' is not a point count like 60log or 7lin");
  if (n < 1 || n > 10000000) throw ConfigError(key, "'" + text + "': point count must be in [1, 10000000]");
  if (n == 1 && lo != hi) throw ConfigError(key, "'" + text + "': one point needs lo == hi");
  if (log_spacing && !(lo > 0.0 && hi > 0.0))
    throw ConfigError(key, "'" + text + "': a log range needs both ends > 0");
  std::vector<double> out(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    const double f = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
    // hi − lo overflows for ends of opposite sign near ±DBL_MAX (found by fuzz/parameter_range):
    // then the weighted form, which cannot overflow; otherwise the usual one (same bits as before).
    const double lin = std::isfinite(hi - lo) ? lo + f * (hi - lo) : (1 - f) * lo + f * hi;
    out[k] = log_spacing ? std::exp(std::log(lo) + f * (std::log(hi) - std::log(lo))) : lin;
  }
  // Ends exactly as typed (no exp/log round-off at the endpoints).
  out.front() = lo;
  out.back() = hi;
  return out;
}

}  // namespace gouge::theory::io
