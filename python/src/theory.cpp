// Every `gouge theory` solver over numpy arrays (gouge.theory): each parameter is a number
// or an array, all broadcast together (numpy's rules), and the result is a dict of arrays of
// the broadcast shape (numpy scalars when every input is a scalar), the columns of the
// CLI's table. Defaults are the CLI's; options (tol, max_iter, model choices) are scalars.
// A bad value raises gouge.ConfigError naming the parameter as the keyword is spelled
// (theta_s, Delta) and the point's index; a solve that does not converge raises
// gouge.NumericalError naming the parameter point, as the CLI does.
#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "broadcast.hpp"
#include "gouge/support/error.hpp"
#include "gouge/theory/chi_fit_form.hpp"
#include "gouge/theory/closure.hpp"
#include "gouge/theory/exponents.hpp"
#include "gouge/theory/external_noise.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/theory/flow_curve.hpp"
#include "gouge/theory/friction_law.hpp"
#include "gouge/theory/hysteresis_loop.hpp"
#include "gouge/theory/yield_threshold.hpp"

namespace py = pybind11;
namespace th = gouge::theory;

namespace gouge::python {
namespace {

// One broadcast parameter: keyword, default (nullopt: required), meaning with its unit.
struct Param {
  std::string name;
  std::optional<double> value;
  std::string meaning;
};
using Spec = std::vector<Param>;

// Scalar options a solver takes besides its broadcast parameters.
struct Option {
  std::string name;
  py::object value;
  std::string meaning;
};

const th::ClosureParams closure_defaults{};
const th::SolverOptions solver_defaults{};

Spec closure_spec(double chi_c_default = closure_defaults.chi_c) {
  const auto& c = closure_defaults;
  return {{"Q", c.Q, "quality factor sqrt(m k_n/eta_n^2), > 0"},
          {"theta_s", c.theta_s, "exponent of P(x) ~ x^theta_s, in (-1, 0)"},
          {"chi_c", chi_c_default, "sliding fraction at rest without noise (finite N), [0, 1)"},
          {"C_R", c.C_R, "prefactor of Eq. 4, R = C_R Q L^2 s^2, > 0"},
          {"C_L", c.C_L, "prefactor of Eq. 5, L_T = C_L/chi, > 0"},
          {"C_chi", c.C_chi, "prefactor of Eq. 8, chi - chi_c = C_chi/2 R^((1+theta_s)/2), > 0"}};
}

Spec concat(Spec a, const Spec& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<Option> solver_options() {
  return {{"tol", py::float_(solver_defaults.rel_tol), "root-finder tolerance in the log variable (relative error)"},
          {"max_iter", py::int_(solver_defaults.max_iter), "root-finder iterations before giving up"}};
}

// Reads positional and keyword arguments against the spec and the options; unknown keywords
// raise ConfigError naming them.
struct Arguments {
  std::vector<std::pair<std::string, py::object>> inputs;
  std::map<std::string, py::object> options;
  const py::object& option(const std::string& name) const { return options.at(name); }
  double number(const std::string& name) const { return option(name).cast<double>(); }
  int integer(const std::string& name) const { return option(name).cast<int>(); }
  std::string text(const std::string& name) const { return py::str(option(name)); }
  bool flag(const std::string& name) const { return option(name).cast<bool>(); }
  th::SolverOptions solver() const {
    th::SolverOptions o;
    o.rel_tol = number("tol");
    o.max_iter = integer("max_iter");
    o.validate();
    return o;
  }
};

Arguments parse(const std::string& fn, const Spec& spec, const std::vector<Option>& opts, const py::args& args,
                const py::kwargs& kwargs) {
  Arguments a;
  std::map<std::string, py::object> given;
  if (args.size() > 1)
    throw ConfigError(fn, fmt::format("takes one positional argument ({}), got {}", spec.front().name, args.size()));
  if (args.size() == 1) given[spec.front().name] = args[0];
  std::set<std::string> known;
  for (const auto& p : spec) known.insert(p.name);
  for (const auto& o : opts) known.insert(o.name);
  for (auto [k, v] : kwargs) {
    const std::string key = py::str(k);
    if (!known.count(key)) {
      std::string allowed;
      for (const auto& p : spec) allowed += (allowed.empty() ? "" : ", ") + p.name;
      for (const auto& o : opts) allowed += ", " + o.name;
      throw ConfigError(key, fmt::format("unknown parameter of gouge.theory.{}; allowed: {}", fn, allowed));
    }
    if (given.count(key)) throw ConfigError(key, "given twice (positionally and by keyword)");
    given[key] = py::reinterpret_borrow<py::object>(v);
  }
  for (const auto& p : spec) {
    auto it = given.find(p.name);
    if (it != given.end()) {
      a.inputs.emplace_back(p.name, it->second);
    } else if (p.value) {
      a.inputs.emplace_back(p.name, py::float_(*p.value));
    } else {
      throw ConfigError(p.name, fmt::format("required by gouge.theory.{}", fn));
    }
  }
  for (const auto& o : opts) {
    auto it = given.find(o.name);
    a.options[o.name] = it != given.end() ? it->second : o.value;
  }
  return a;
}

std::string doc(const std::string& head, const Spec& spec, const std::vector<Option>& opts, const std::string& returns) {
  std::string d = head + "\n\nParameters (numbers or arrays, broadcast together; the first may be positional)\n";
  for (const auto& p : spec)
    d += p.value ? fmt::format("    {} = {:g}: {}\n", p.name, *p.value, p.meaning)
                 : fmt::format("    {} (required): {}\n", p.name, p.meaning);
  d += "\nOptions (scalars)\n";
  for (const auto& o : opts) d += fmt::format("    {} = {}: {}\n", o.name, std::string(py::repr(o.value)), o.meaning);
  return d + "\nReturns\n    " + returns + "\n";
}

// `what` (a callable returning the point's description) is formatted only on failure: an
// eager fmt::format of the point cost 6 µs per point, 80× the solve (python/bench).
template <class What>
void require_converged(bool converged, const What& what, double residual) {
  if (!converged)
    throw NumericalError(fmt::format("{}: solver did not converge (residual {:.3g}); raise max_iter or tol", what(),
                                     residual));
}

std::vector<Output> columns(std::initializer_list<const char*> reals, std::initializer_list<const char*> ints = {},
                            std::initializer_list<const char*> bools = {}) {
  std::vector<Output> out;
  for (auto n : reals) out.push_back({n, Kind::real});
  for (auto n : ints) out.push_back({n, Kind::integer});
  for (auto n : bools) out.push_back({n, Kind::boolean});
  return out;
}

// in[] order of closure_spec after (first, Delta): Q, theta_s, chi_c, C_R, C_L, C_chi.
th::ClosureParams closure_at(const double* v) {
  th::ClosureParams p;
  p.Delta = v[0];
  p.Q = v[1];
  p.theta_s = v[2];
  p.chi_c = v[3];
  p.C_R = v[4];
  p.C_L = v[5];
  p.C_chi = v[6];
  return p;
}

// ---- closure ----------------------------------------------------------------------------
const Spec& closure_full() {
  static const Spec s = concat({{"I", std::nullopt, "inertial number I = gammadot D sqrt(rho/p), > 0"},
                                {"Delta", closure_defaults.Delta, "contact deflection Delta = p/k_n, > 0"}},
                               closure_spec());
  return s;
}

py::dict closure(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("closure", closure_full(), solver_options(), args, kwargs);
  const th::SolverOptions o = a.solver();
  return Broadcast(a.inputs).run(columns({"s", "chi", "L_T", "R", "delta_f", "residual"}, {"iterations"}),
                                 [&o](const double* in, double* out) {
                                   const th::ClosureParams p = closure_at(in + 1);
                                   const th::ClosureSolution r = th::solve_closure(in[0], p, o);
                                   require_converged(
                                       r.converged, [&] { return "closure at " + th::detail::point(in[0], p); },
                                       r.residual);
                                   out[0] = r.s;
                                   out[1] = r.chi;
                                   out[2] = r.L_T;
                                   out[3] = r.R;
                                   out[4] = r.delta_f;
                                   out[5] = r.residual;
                                   out[6] = r.iterations;
                                 });
}

// ---- finite size ------------------------------------------------------------------------
const Spec& finite_size_spec() {
  static const Spec s{{"I", std::nullopt, "inertial number, > 0"},
                      {"Delta", 1e-4, "contact deflection Delta = p/k_n, > 0"},
                      {"Q", 1.0, "quality factor, > 0"},
                      {"theta_s", -1.0 / 3.0, "exponent theta_s, in (-1, 0)"},
                      {"chi_c", 0.01, "plateau chi(I -> 0), [0, 1) (the CLI's default)"},
                      {"C", 1.0, "prefactor of Eq. A.2, > 0"}};
  return s;
}

py::dict finite_size(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("finite_size", finite_size_spec(), solver_options(), args, kwargs);
  const th::SolverOptions o = a.solver();
  return Broadcast(a.inputs).run(columns({"s", "chi", "residual"}, {"iterations"}), [&o](const double* in, double* out) {
    const th::FiniteSizeParams p{in[1], in[2], in[3], in[4], in[5]};
    const th::FiniteSizeSolution r = th::solve_finite_size(in[0], p, o);
    require_converged(r.converged, [&] { return fmt::format("finite-size at I={:g}", in[0]); }, r.residual);
    out[0] = r.s;
    out[1] = r.chi;
    out[2] = r.residual;
    out[3] = r.iterations;
  });
}

// ---- external noise ---------------------------------------------------------------------
const Spec& noise_spec() {
  static const Spec s = concat(
      concat({{"I", std::nullopt, "inertial number, > 0"}, {"Delta", 1e-4, "contact deflection Delta = p/k_n, > 0"}},
             closure_spec()),
      {{"V", 1e-6, "external noise amplitude V = sqrt(E_e/(k_n D^2/2)), >= 0 (the CLI's default)"},
       {"C_ext", 1.0, "prefactor of R_ext = C_ext V^2/Delta^2, > 0"}});
  return s;
}

th::NoiseParams noise_at(const double* in) {  // in[0] = Delta ... C_chi, V, C_ext
  th::NoiseParams n;
  n.closure = closure_at(in);
  n.V = in[7];
  n.C_ext = in[8];
  return n;
}

py::dict noise(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("noise", noise_spec(), solver_options(), args, kwargs);
  const th::SolverOptions o = a.solver();
  return Broadcast(a.inputs).run(
      columns({"s", "R_tot", "R", "R_ext", "chi", "L_T", "delta_f", "I_dagger", "residual"}, {"iterations"}),
      [&o](const double* in, double* out) {
        const th::NoiseParams n = noise_at(in + 1);
        const th::NoiseSolution r = th::solve_external_noise(in[0], n, o);
        require_converged(
            r.converged, [&] { return "noise at " + th::detail::point(in[0], n.closure); }, r.residual);
        const double v[] = {r.s, r.R_tot, r.R, r.R_ext, r.chi, r.L_T, r.delta_f, th::crossover_inertial_number(n),
                            r.residual, static_cast<double>(r.iterations)};
        std::copy(std::begin(v), std::end(v), out);
      });
}

// ---- yield threshold --------------------------------------------------------------------
const Spec& yield_spec() {
  static const Spec s = concat(concat({{"delta_mu", std::nullopt, "mu_c - mu of the static state, in (0, mu_c)"},
                                       {"Delta", 1e-4, "contact deflection Delta = p/k_n, > 0"}},
                                      closure_spec()),
                               {{"C_ext", 1.0, "prefactor of R_ext = C_ext V^2/Delta^2, > 0"},
                                {"mu_c", 0.2, "mu_c of Eq. 2, > 0"},
                                {"b", 0.3, "b of g = 1 - b chi, > 0"}});
  return s;
}

py::dict yield_threshold(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("yield_threshold", yield_spec(), {}, args, kwargs);
  return Broadcast(a.inputs).run(columns({"V_yield", "chi_yield"}), [](const double* in, double* out) {
    th::NoiseParams n;
    n.closure = closure_at(in + 1);
    n.C_ext = in[8];
    const th::YieldThreshold y = th::yield_threshold(in[0], in[9], th::LinearWeakening{in[10]}, n);
    out[0] = y.V;
    out[1] = y.chi;
  });
}

// ---- friction law -----------------------------------------------------------------------
const Spec& law_spec() {
  static const Spec s = concat(
      concat({{"Delta", 1e-4, "contact deflection Delta = p/k_n, > 0"},
              {"mu_c", 0.2, "mu_c of Eq. 2, > 0"},
              {"c1", 1.4, "c1 of Eq. 2, >= 0"},
              {"b", 0.3, "b of g(chi), > 0"},
              {"I1", 0.3, "saturation I1 (saturating=True), > 0"}},
             closure_spec()),
      {{"C", 1.0, "prefactor of Eq. A.2 (chi='finite-size'), > 0"},
       {"V", 0.0, "external noise amplitude (chi='noise'), >= 0"},
       {"C_ext", 1.0, "R_ext = C_ext V^2/Delta^2 (chi='noise'), > 0"},
       {"a1", 0.0, "Eq. A.1 a1 (chi='fit'; illustrative default, not from the paper), >= 0"},
       {"a2", 1.0, "Eq. A.1 a2 (chi='fit'), >= 0"},
       {"a3", 0.4, "Eq. A.1 a3 (chi='fit'), > 0"},
       {"a4", 1.0, "Eq. A.1 a4 (chi='fit'), >= 0"}});
  return s;
}
constexpr std::size_t law_size = 18;  // entries of law_spec()

std::vector<Option> law_options() {
  std::vector<Option> o{
      {"chi", py::str("closure"), "chi model: 'closure' (Eqs. 4, 5, 8), 'finite-size' (Eq. A.2), 'noise' (Eq. 13), 'fit' (Eq. A.1)"},
      {"g", py::str("linear"), "weakening g(chi): 'linear' 1 - b chi, 'exponential' exp(-b chi)"},
      {"saturating", py::bool_(false), "rate term c1 I1/(1 + I1/I) instead of c1 I"}};
  for (auto& s : solver_options()) o.push_back(s);
  return o;
}

struct LawChoice {
  std::string chi, g;
  bool saturating = false;
  th::SolverOptions solver;
};

LawChoice law_choice(const Arguments& a) {
  LawChoice c{a.text("chi"), a.text("g"), a.flag("saturating"), a.solver()};
  if (c.chi == "finite_size") c.chi = "finite-size";
  if (c.chi != "closure" && c.chi != "finite-size" && c.chi != "noise" && c.chi != "fit")
    throw ConfigError("chi", c.chi, "'closure', 'finite-size', 'noise' or 'fit'");
  if (c.g != "linear" && c.g != "exponential") throw ConfigError("g", c.g, "'linear' or 'exponential'");
  return c;
}

// As the CLI's make_law (cli/theory_command.cpp); v[] in law_spec() order.
th::FrictionLaw make_law(const double* v, const LawChoice& c) {
  const th::FrictionParams fp{v[1], v[2], c.saturating, v[4]};
  const th::Weakening w = c.g == "linear" ? th::Weakening{th::LinearWeakening{v[3]}}
                                          : th::Weakening{th::ExponentialWeakening{v[3]}};
  th::ClosureParams cp;
  cp.Delta = v[0];
  cp.Q = v[5];
  cp.theta_s = v[6];
  cp.chi_c = v[7];
  cp.C_R = v[8];
  cp.C_L = v[9];
  cp.C_chi = v[10];
  th::ChiModel chi;
  if (c.chi == "closure") {
    chi = th::ClosureChi{cp};
  } else if (c.chi == "finite-size") {
    chi = th::FiniteSizeChi{{cp.Delta, cp.Q, cp.theta_s, cp.chi_c, v[11]}};
  } else if (c.chi == "noise") {
    chi = th::NoiseChi{{cp, v[12], v[13]}};
  } else {
    chi = th::FitFormChi{{v[14], v[15], v[16], v[17]}, cp.Delta};
  }
  return th::FrictionLaw(fp, w, chi, c.solver);
}

// The law of the previous point, rebuilt only when a law parameter changes (a sweep over I
// at fixed parameters builds one law, as the CLI does).
class LawCache {
 public:
  explicit LawCache(LawChoice c) : choice_(std::move(c)) {}
  const th::FrictionLaw& at(const double* v) {
    if (!law_ || !std::equal(v, v + law_size, key_.begin())) {
      law_ = std::make_unique<th::FrictionLaw>(make_law(v, choice_));
      std::copy(v, v + law_size, key_.begin());
    }
    return *law_;
  }

 private:
  LawChoice choice_;
  std::unique_ptr<th::FrictionLaw> law_;
  std::array<double, law_size> key_{};
};

const Spec& mu_spec() {
  static const Spec s = concat({{"I", std::nullopt, "inertial number, >= 0 (0: the limit 0+)"}}, law_spec());
  return s;
}

py::dict mu(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("mu", mu_spec(), law_options(), args, kwargs);
  auto cache = std::make_shared<LawCache>(law_choice(a));
  return Broadcast(a.inputs).run(columns({"s", "chi", "g", "mu", "residual"}, {"iterations"}),
                                 [cache](const double* in, double* out) {
                                   const th::FrictionPoint p = cache->at(in + 1).evaluate(in[0]);
                                   require_converged(p.converged, [&] { return fmt::format("mu at I={:g}", p.I); }, p.residual);
                                   const double v[] = {p.s, p.chi, p.g, p.mu, p.residual,
                                                       static_cast<double>(p.iterations)};
                                   std::copy(std::begin(v), std::end(v), out);
                                 });
}

const th::FlowCurveOptions flow_defaults{};

std::vector<Option> flow_options() {
  std::vector<Option> o = law_options();
  o.push_back({"I0", py::float_(flow_defaults.I0), "reference I0 of Delta_mu_hyst = mu(I0) - mu(I*)"});
  o.push_back({"I_min", py::float_(flow_defaults.I_min), "smallest I scanned for the minimum"});
  o.push_back({"I_max", py::float_(flow_defaults.I_max), "largest I scanned for the minimum"});
  return o;
}

py::dict flow_curve(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("flow_curve", law_spec(), flow_options(), args, kwargs);
  const LawChoice c = law_choice(a);
  th::FlowCurveOptions fo;
  fo.I0 = a.number("I0");
  fo.I_min = a.number("I_min");
  fo.I_max = a.number("I_max");
  return Broadcast(a.inputs).run(
      columns({"I_barrier", "mu_barrier", "I_star", "mu_star", "mu_I0", "Delta_mu_hyst", "mu_static", "mu_start",
               "mu_stop", "mu_rest", "hysteresis_width", "I_start", "I_drop"},
              {"regime", "n_extrema"},
              {"has_creep_maximum", "has_minimum", "Delta_mu_hyst_defined", "has_start_jump", "drops_to_creep"}),
      [c, fo](const double* in, double* out) {
        const th::FlowCurveFeatures f = th::analyze_flow_curve(make_law(in, c), fo);
        auto flag = [](bool b) { return b ? 1.0 : 0.0; };
        const double v[] = {f.I_barrier, f.mu_barrier, f.I_star, f.mu_star, f.mu_I0, f.Delta_mu_hyst,
                            f.mu_static, f.mu_start, f.mu_stop, f.mu_rest, f.hysteresis_width, f.I_start,
                            f.I_drop, static_cast<double>(f.regime), static_cast<double>(f.extrema.size()),
                            flag(f.has_creep_maximum), flag(f.has_minimum), flag(f.Delta_mu_hyst_defined),
                            flag(f.has_start_jump), flag(f.drops_to_creep)};
        std::copy(std::begin(v), std::end(v), out);
      });
}

// ---- hysteresis loop --------------------------------------------------------------------
const th::LoopParams loop_defaults{};

const Spec& loop_spec() {
  static const Spec s = concat({{"rate", loop_defaults.rate, "|d mu_app/dt| [1/time, time in D sqrt(rho/p)], > 0"},
                                {"tau", loop_defaults.tau, "relaxation time of I [time], > 0"},
                                {"mu_max", loop_defaults.mu_max, "top of the ramp, > mu_min"},
                                {"mu_min", loop_defaults.mu_min, "start and end of the ramp, >= 0"}},
                               law_spec());
  return s;
}

std::vector<Option> loop_options() {
  std::vector<Option> o = law_options();
  o.push_back({"cycles", py::int_(loop_defaults.cycles), "number of up-down ramps"});
  o.push_back({"ode_rel_tol", py::float_(loop_defaults.rel_tol), "Odeint relative error tolerance"});
  o.push_back({"ode_abs_tol", py::float_(loop_defaults.abs_tol), "Odeint absolute error tolerance on I"});
  return o;
}

// The scalar options (read with the GIL), then per point the broadcast ones.
th::LoopParams loop_options_of(const Arguments& a) {
  th::LoopParams lp;
  lp.cycles = a.integer("cycles");
  lp.rel_tol = a.number("ode_rel_tol");
  lp.abs_tol = a.number("ode_abs_tol");
  return lp;
}
th::LoopParams loop_params(const double* in, th::LoopParams lp) {
  lp.rate = in[0];
  lp.tau = in[1];
  lp.mu_max = in[2];
  lp.mu_min = in[3];
  return lp;
}

// Library keys of the loop options → the keywords.
template <class F>
auto with_loop_keys(F&& f) {
  try {
    return f();
  } catch (const ConfigError& e) {
    if (e.key() == "rel_tol") throw ConfigError("ode_rel_tol", e.what());
    if (e.key() == "abs_tol") throw ConfigError("ode_abs_tol", e.what());
    throw;
  }
}

py::dict loop_summary(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("loop_summary", loop_spec(), loop_options(), args, kwargs);
  const LawChoice c = law_choice(a);
  const th::LoopParams base = loop_options_of(a);
  return with_loop_keys([&] {
    return Broadcast(a.inputs).run(
        columns({"mu_start", "mu_stop", "width", "I_peak", "predicted_mu_static", "predicted_mu_rest",
                 "predicted_mu_start", "predicted_mu_stop"},
                {"steps"}, {"started", "stopped"}),
        [base, c](const double* in, double* out) {
          const th::FrictionLaw law = make_law(in + 4, c);
          const th::LoopResult r = th::run_hysteresis_loop(law, loop_params(in, base));
          const th::FlowCurveFeatures f = th::analyze_flow_curve(law);
          const double v[] = {r.mu_start,   r.mu_stop,  r.mu_start - r.mu_stop, r.I_peak,
                              f.mu_static,  f.mu_rest,  f.mu_start,              f.mu_stop,
                              static_cast<double>(r.steps), r.started ? 1.0 : 0.0, r.stopped ? 1.0 : 0.0};
          std::copy(std::begin(v), std::end(v), out);
        });
  });
}

py::dict loop(const py::kwargs& kwargs) {
  const Arguments a = parse("loop", loop_spec(), loop_options(), py::args(), kwargs);
  const LawChoice c = law_choice(a);
  std::vector<double> v;
  for (const auto& [name, value] : a.inputs) {
    const auto arr = py::array_t<double, py::array::forcecast>::ensure(value);
    if (!arr || arr.ndim() != 0)
      throw ConfigError(name, "a loop trace needs single parameter values; use gouge.theory.loop_summary for arrays");
    v.push_back(*arr.data());
  }
  const th::LoopParams base = loop_options_of(a);
  th::LoopResult r;
  th::FlowCurveFeatures f;
  with_loop_keys([&] {
    py::gil_scoped_release nogil;
    const th::FrictionLaw law = make_law(v.data() + 4, c);
    r = th::run_hysteresis_loop(law, loop_params(v.data(), base));
    f = th::analyze_flow_curve(law);
    return 0;
  });
  const std::size_t n = r.samples.size();
  py::array_t<double> t(n), mu_app(n), I(n);
  py::array_t<bool> flowing(n);
  for (std::size_t k = 0; k < n; ++k) {
    t.mutable_at(k) = r.samples[k].t;
    mu_app.mutable_at(k) = r.samples[k].mu_app;
    I.mutable_at(k) = r.samples[k].I;
    flowing.mutable_at(k) = r.samples[k].flowing;
  }
  py::list events;
  for (const auto& e : r.events) {
    py::dict d;
    d["kind"] = e.kind == th::LoopEventKind::start ? "start" : "stop";
    d["cycle"] = e.cycle;
    d["t"] = e.t;
    d["mu_app"] = e.mu_app;
    events.append(d);
  }
  py::dict d;
  d["t"] = t;
  d["mu_app"] = mu_app;
  d["I"] = I;
  d["flowing"] = flowing;
  d["events"] = events;
  d["mu_start"] = r.mu_start;
  d["mu_stop"] = r.mu_stop;
  d["started"] = r.started;
  d["stopped"] = r.stopped;
  d["I_peak"] = r.I_peak;
  d["predicted_mu_static"] = f.mu_static;
  d["predicted_mu_rest"] = f.mu_rest;
  d["predicted_mu_start"] = f.mu_start;
  d["predicted_mu_stop"] = f.mu_stop;
  d["steps"] = r.steps;
  d["rhs_evaluations"] = r.rhs_evaluations;
  return d;
}

// ---- closed forms -----------------------------------------------------------------------
const Spec& exponents_spec() {
  static const Spec s{{"theta_s", -1.0 / 3.0, "exponent of P(x) ~ x^theta_s, in (-1, 0)"}};
  return s;
}

py::dict exponents(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("exponents", exponents_spec(), {}, args, kwargs);
  return Broadcast(a.inputs).run(columns({"alpha", "gamma", "beta"}), [](const double* in, double* out) {
    const th::Exponents e = th::exponents(in[0]);
    out[0] = e.alpha;
    out[1] = e.gamma;
    out[2] = e.beta;
  });
}

const Spec& chi_fit_form_spec() {
  const th::ChiFitForm f{};
  static const Spec s{{"s", std::nullopt, "scaling variable s = I/Delta^(1/4), >= 0"},
                      {"a1", f.a1, "a1 = chi(0)^2, >= 0"},
                      {"a2", f.a2, ">= 0, a1 + a2 > 0"},
                      {"a3", f.a3, "> 0"},
                      {"a4", f.a4, ">= 0"}};
  return s;
}

py::dict chi_fit_form(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("chi_fit_form", chi_fit_form_spec(), {}, args, kwargs);
  return Broadcast(a.inputs).run(columns({"chi"}), [](const double* in, double* out) {
    const th::ChiFitForm f{in[1], in[2], in[3], in[4]};
    f.validate();
    if (!(in[0] >= 0)) throw ConfigError("s", in[0], ">= 0");
    out[0] = f(in[0]);
  });
}

}  // namespace

void bind_theory(py::module_& outer) {
  py::module_ m = outer.def_submodule("theory", "The mean-field theory of DeGiuli & Wyart (2017), vectorised.");
  const std::vector<Option> solver = solver_options();
  m.def("closure", &closure,
        doc("chi, L_T, R and delta_f of the noise closure (Eqs. 4, 5, 8; delta_f = R^(1/2), Eqs. 6, 12) at\n"
            "inertial number I: R = C_R Q L_T^2 s^2, L_T = C_L/chi, chi - chi_c = C_chi/2 R^((1+theta_s)/2),\n"
            "s = I/Delta^(1/4). For chi_c = 0 the solution is the power law of Eqs. 9-12. As\n"
            "`gouge theory closure`. Dimensionless (D = rho = p = 1, so I = gammadot, Delta = 1/k_n).",
            closure_full(), solver,
            "dict of arrays: s, chi, L_T, R, delta_f, residual (|ln lhs - ln rhs| of Eq. 8), iterations")
            .c_str());
  m.def("finite_size", &finite_size,
        doc("chi from the finite-size equation (SI, Eq. A.2): chi^2 (chi - chi_c)^(2/(1+theta_s)) = C Q s^2,\n"
            "s = I/Delta^(1/4). As `gouge theory finite-size`. Dimensionless.",
            finite_size_spec(), solver, "dict of arrays: s, chi, residual, iterations")
            .c_str());
  m.def("noise", &noise,
        doc("The closure with external noise (Eq. 13): R_tot = R + R_ext, R_ext = C_ext V^2/Delta^2, chi from\n"
            "Eq. 8 with R_tot; I_dagger ~ V^(2+theta_s) Delta^(-7/4-theta_s) Q^(-1/2) is the crossover where\n"
            "the noiseless R equals R_ext. As `gouge theory noise`. Dimensionless.",
            noise_spec(), solver,
            "dict of arrays: s, R_tot, R, R_ext, chi, L_T, delta_f, I_dagger, residual, iterations")
            .c_str());
  m.def("yield_threshold", &yield_threshold,
        doc("Noise amplitude V that makes a static packing at mu = mu_c - delta_mu flow, for g = 1 - b chi\n"
            "(end of 'External noise'; with chi_c = 0, V = C Delta delta_mu^(1/(1+theta_s))). Closed form.\n"
            "As `gouge theory noise --yield`. Dimensionless.",
            yield_spec(), {}, "dict of arrays: V_yield, chi_yield")
            .c_str());
  m.def("mu", &mu,
        doc("The friction law, Eq. 2: mu(I) = mu_c g(chi(I)) + c1 I (or c1 I1/(1 + I1/I) when saturating),\n"
            "chi(I) from the model `chi`. As `gouge theory mu`. Dimensionless.",
            mu_spec(), law_options(), "dict of arrays: s, chi, g, mu, residual, iterations")
            .c_str());
  m.def("flow_curve", &flow_curve,
        doc("Features of the flow curve mu(I) of Eq. 2 (Fig. 1a, 1d, 6b, SI Fig. A.1) per parameter point, as a\n"
            "slow stress ramp sees them: regime (0 monotonic, 1 weakening, 2 creep), the creep maximum\n"
            "(I_barrier, mu_barrier), the minimum (I_star, mu_star), Delta_mu_hyst = mu(I0) - mu(I_star)\n"
            "(defined when I0 < I_star), mu_static = mu(0+), mu_start, mu_stop, mu_rest, the loop's width\n"
            "mu_start - mu_stop, I_start, I_drop. As `gouge theory mu --summary`. Dimensionless.",
            law_spec(), flow_options(),
            "dict of arrays: I_barrier, mu_barrier, I_star, mu_star, mu_I0, Delta_mu_hyst, mu_static,\n"
            "    mu_start, mu_stop, mu_rest, hysteresis_width, I_start, I_drop (floats); regime, n_extrema\n"
            "    (ints); has_creep_maximum, has_minimum, Delta_mu_hyst_defined, has_start_jump,\n"
            "    drops_to_creep (bools)")
            .c_str());
  m.def("loop", &loop,
        doc("The hysteresis loop of Fig. 1a as dynamics, tau dI/dt = mu_app(t) - mu(I), mu_app ramped from\n"
            "mu_min to mu_max and back `cycles` times at |d mu_app/dt| = rate (Boost.Odeint, Dormand-Prince\n"
            "5(4)). One parameter point (scalars only; loop_summary takes arrays). As `gouge theory loop`.\n"
            "Time in D sqrt(rho/p).",
            loop_spec(), loop_options(),
            "dict: t, mu_app, I, flowing (arrays over the accepted steps), events (list of dicts kind,\n"
            "    cycle, t, mu_app), mu_start, mu_stop, started, stopped, I_peak, predicted_mu_static,\n"
            "    predicted_mu_rest, predicted_mu_start, predicted_mu_stop, steps, rhs_evaluations")
            .c_str());
  m.def("loop_summary", &loop_summary,
        doc("The hysteresis loop (see loop) per parameter point: measured mu_start, mu_stop and the flow\n"
            "curve's predictions. As `gouge theory loop --summary`.",
            loop_spec(), loop_options(),
            "dict of arrays: mu_start, mu_stop, width, I_peak, predicted_mu_static, predicted_mu_rest,\n"
            "    predicted_mu_start, predicted_mu_stop, steps, started, stopped")
            .c_str());
  m.def("exponents", &exponents,
        doc("The predicted exponents of Eqs. 9-12 as functions of theta_s: chi ~ s^alpha, L_T ~ s^-alpha,\n"
            "R ~ s^gamma, delta_f ~ s^beta; alpha = (1+theta_s)/(2+theta_s), gamma = 2/(2+theta_s),\n"
            "beta = 1/(2+theta_s).",
            exponents_spec(), {}, "dict of arrays: alpha, gamma, beta")
            .c_str());
  m.def("chi_fit_form", &chi_fit_form,
        doc("The SI's empirical form of chi (Eq. A.1): chi(s) = sqrt(a1 + a2 s^(2 a3)) / (1 + a4 s^a3).",
            chi_fit_form_spec(), {}, "dict of arrays: chi")
            .c_str());
  // The C++ reference of python/bench/closure_overhead.py: the plain loop a C++ caller would
  // write (contiguous I, one parameter set, no broadcasting, no dict), timed in the same process.
  m.def(
      "_closure_loop",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& I, double Delta, double chi_c) {
        th::ClosureParams p;
        p.Delta = Delta;
        p.chi_c = chi_c;
        py::array_t<double> chi(I.size());
        const double* in = I.data();
        double* out = chi.mutable_data();
        {
          py::gil_scoped_release nogil;
          for (py::ssize_t k = 0; k < I.size(); ++k) out[k] = th::solve_closure(in[k], p).chi;
        }
        return chi;
      },
      py::arg("I"), py::arg("Delta"), py::arg("chi_c"), "Benchmark reference (python/bench): chi of the closure in a plain C++ loop.");
}

}  // namespace gouge::python
