// Every `gouge theory` solver over numpy arrays (gouge.theory): each parameter is a number
// or an array, all broadcast together (numpy's rules), and the result is a dict of arrays of
// the broadcast shape (numpy scalars when every input is a scalar), the columns of the
// CLI's table. Defaults are the CLI's; options (tol, max_iter, model choices) are scalars.
// `params=FILE` takes the parameters not given as keywords from a theory parameter file
// (theory/io/params_file, as `--params`). A bad value raises gouge.ConfigError naming the
// parameter as the keyword is spelled (theta_s, Delta) and the point's index; a solve that
// does not converge raises gouge.NumericalError naming the parameter point, as the CLI does.
#include <algorithm>
#include <array>
#include <filesystem>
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
#include "gouge/theory/io/params_file.hpp"
#include "gouge/theory/io/run_pdf.hpp"
#include "gouge/theory/tabulated_pdf.hpp"
#include "gouge/theory/yield_threshold.hpp"

namespace py = pybind11;
namespace th = gouge::theory;

namespace gouge::python {
namespace {

// One broadcast parameter: keyword (= the library's field and the params file's key),
// default (nullopt: required), meaning with its range.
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
using Options = std::vector<Option>;

Spec operator+(Spec a, const Spec& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
Options operator+(Options a, const Options& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const th::ClosureParams closure_defaults{};
const th::SolverOptions solver_defaults{};
const th::FrictionParams friction_defaults{};
const th::LoopParams loop_defaults{};
const th::FlowCurveOptions flow_defaults{};

const Param Delta_param{"Delta", closure_defaults.Delta, "contact deflection Delta = p/k_n, > 0"};

Spec closure_spec(double chi_c_default = closure_defaults.chi_c) {
  const auto& c = closure_defaults;
  return {{"Q", c.Q, "quality factor sqrt(m k_n/eta_n^2), > 0"},
          {"theta_s", c.theta_s, "exponent of P(x) ~ x^theta_s, in (-1, 0)"},
          {"chi_c", chi_c_default, "sliding fraction at rest without noise (finite N), [0, 1)"},
          {"C_R", c.C_R, "prefactor of Eq. 4, R = C_R Q L^2 s^2, > 0"},
          {"C_L", c.C_L, "prefactor of Eq. 5, L_T = C_L/chi, > 0"},
          {"C_chi", c.C_chi, "prefactor of Eq. 8, chi - chi_c = C_chi/2 R^((1+theta_s)/2) (law='hertz':\n"
          "        R^(3(1+theta_s)/5)), > 0"}};
}

// Options hold Python objects: built per call, never static (a static py::object would be
// released after the interpreter has shut down).
Options solver_options() {
  return {{"tol", py::float_(solver_defaults.rel_tol), "root-finder tolerance in the log variable (relative error)"},
          {"max_iter", py::int_(solver_defaults.max_iter), "root-finder iterations before giving up"}};
}

// The contact law of the noise force (theory/exponents.hpp, docs/theory.md "Hertzian contacts"),
// as `--law`: an option of every solver whose chi comes from the closure's parameters.
Option law_option() {
  return {"law", py::str("linear"),
          "contact law of the noise force: 'linear' (delta_f = R^(1/2), Eq. 6) or 'hertz' (delta_f =\n"
          "        (5R/4)^(3/5), chi - chi_c = C_chi/2 R^(3(1+theta_s)/5)); a parameter file's law (its\n"
          "        provenance, as `gouge report` writes it for a Hertz family) when not given"};
}

// Reads positional and keyword arguments against the spec and the options (every solver
// also takes `params`); unknown keywords raise ConfigError naming them.
struct Arguments {
  std::vector<std::pair<std::string, py::object>> inputs;  // in spec order
  std::map<std::string, py::object> options;
  std::set<std::string> given;  // parameters and options given by the caller (not defaults, not the file)
  const Spec* spec = nullptr;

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
  // The output columns the caller asked for (option `columns`), in the order asked.
  template <class R>
  std::vector<Column<R>> select(const std::vector<Column<R>>& all) const {
    const py::object& c = option("columns");
    if (c.is_none()) return all;
    std::vector<std::string> names;
    if (PyUnicode_Check(c.ptr())) {
      names.push_back(c.cast<std::string>());
    } else {
      for (auto n : c) names.push_back(py::str(n));
    }
    std::vector<Column<R>> out;
    for (const auto& n : names) {
      auto it = std::find_if(all.begin(), all.end(), [&](const Column<R>& k) { return n == k.name; });
      if (it == all.end()) {
        std::string allowed;
        for (const auto& k : all) allowed += (allowed.empty() ? "" : ", ") + std::string(k.name);
        throw ConfigError("columns", n, "one of " + allowed);
      }
      out.push_back(*it);
    }
    return out;
  }
  // Position of parameter `name` in the per-point input (spec order).
  std::size_t slot(const std::string& name) const {
    for (std::size_t k = 0; k < spec->size(); ++k)
      if ((*spec)[k].name == name) return k;
    throw std::logic_error("gouge.theory: no parameter " + name);
  }
};

Option columns_option() {
  return {"columns", py::none(),
          "names of the output columns to compute and return (a str or a list); None: all.\n"
          "        Fewer columns allocate less: at 10^6 points each one is 8 MB to fill"};
}

Option params_option() {
  return {"params", py::none(),
          "a theory parameter file (TOML, docs/theory.md; as --params): values for the\n"
          "        parameters not given as keywords"};
}

Arguments parse(const std::string& fn, const Spec& spec, Options opts, const py::args& args, const py::kwargs& kwargs) {
  opts.push_back(params_option());
  opts.push_back(columns_option());
  Arguments a;
  a.spec = &spec;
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
  for (const auto& [k, v] : given) a.given.insert(k);
  th::io::ParamsFile file;
  if (auto it = given.find("params"); it != given.end() && !it->second.is_none()) {
    const std::string path = path_text(it->second);
    try {
      file = th::io::read_params_file(path);
    } catch (const ConfigError& e) {  // names the file's key; reported under `params`
      throw ConfigError("params", fmt::format("{}: {}", path, e.what()));
    }
  }
  for (const auto& p : spec) {
    if (auto it = given.find(p.name); it != given.end()) {
      a.inputs.emplace_back(p.name, it->second);
    } else if (const auto v = file.value(p.name)) {
      a.inputs.emplace_back(p.name, py::float_(*v));
    } else if (p.value) {
      a.inputs.emplace_back(p.name, py::float_(*p.value));
    } else {
      throw ConfigError(p.name, fmt::format("required by gouge.theory.{}", fn));
    }
  }
  for (const auto& o : opts) {
    auto it = given.find(o.name);
    a.options[o.name] = it != given.end() ? it->second : o.value;
    // a parameter file calibrated on Hertz runs says so; the keyword wins (as --law)
    if (const auto law = file.provenance.find("law"); o.name == "law" && it == given.end() && law != file.provenance.end())
      a.options[o.name] = py::str(law->second);
  }
  return a;
}

std::string doc(const std::string& head, const Spec& spec, Options opts, const std::string& returns) {
  opts.push_back(params_option());
  opts.push_back(columns_option());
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

double flag(bool b) { return b ? 1.0 : 0.0; }

// Where Delta and the closure parameters sit in a point's inputs, and the contact law.
struct ClosureSlots {
  std::size_t Delta, Q, theta_s, chi_c, C_R, C_L, C_chi;
  th::ContactLaw law;
  explicit ClosureSlots(const Arguments& a)
      : Delta(a.slot("Delta")), Q(a.slot("Q")), theta_s(a.slot("theta_s")), chi_c(a.slot("chi_c")),
        C_R(a.slot("C_R")), C_L(a.slot("C_L")), C_chi(a.slot("C_chi")),
        law(th::parse_contact_law("law", a.text("law").c_str())) {}
  th::ClosureParams at(const double* v) const {
    th::ClosureParams p;
    p.law = law;
    p.Delta = v[Delta];
    p.Q = v[Q];
    p.theta_s = v[theta_s];
    p.chi_c = v[chi_c];
    p.C_R = v[C_R];
    p.C_L = v[C_L];
    p.C_chi = v[C_chi];
    return p;
  }
};

// ---- closure (Eqs. 4, 5, 8; or Eq. 7 on a tabulated P(x)) -------------------------------
const Spec& closure_full() {
  static const Spec s =
      Spec{{"I", std::nullopt, "inertial number I = gammadot D sqrt(rho/p), > 0"}, Delta_param} + closure_spec();
  return s;
}

// A TabulatedPdf from a run file's path, from read_run's "pdf" dict (edges, density, below,
// total) or from {"edges", "density", "below_mass"}.
th::TabulatedPdf tabulated_pdf(const py::object& o) {
  if (!PyDict_Check(o.ptr())) return th::io::read_run_pdf(path_text(o));
  const py::dict d = o.cast<py::dict>();
  for (const char* k : {"edges", "density"})
    if (!d.contains(k)) throw ConfigError("pdf", fmt::format("a P(x) dict needs '{}' (and 'below_mass', or 'below' and 'total')", k));
  th::TabulatedPdf P;
  P.edges = d["edges"].cast<std::vector<double>>();
  P.density = d["density"].cast<std::vector<double>>();
  if (d.contains("below_mass")) {
    P.below_mass = d["below_mass"].cast<double>();
  } else if (d.contains("below") && d.contains("total")) {
    const double total = d["total"].cast<double>();
    if (!(total > 0)) throw ConfigError("pdf.total", total, "> 0");
    P.below_mass = d["below"].cast<double>() / total;
  } else {
    throw ConfigError("pdf", "a P(x) dict needs 'below_mass', or 'below' and 'total'");
  }
  P.validate();
  return P;
}

using CS = th::ClosureSolution;
using TS = th::TabulatedClosureSolution;

py::dict closure(const py::args& args, const py::kwargs& kwargs) {
  Options opts = solver_options();
  opts.push_back({"pdf", py::none(), "P(x) for Eq. 7 instead of Eq. 8's power law"});
  opts.push_back(law_option());
  const Arguments a = parse("closure", closure_full(), opts, args, kwargs);
  const th::SolverOptions o = a.solver();
  const ClosureSlots cs(a);
  if (!a.option("pdf").is_none()) {
    for (const char* unused : {"theta_s", "C_chi"})
      if (a.given.count(unused))
        throw ConfigError(unused, "is not used with pdf (Eq. 7 on the tabulated P(x) replaces Eq. 8's power law)");
    const th::TabulatedPdf P = tabulated_pdf(a.option("pdf"));
    static const std::vector<Column<TS>> cols{
        {"s", [](const TS& r) { return r.s; }},
        {"chi", [](const TS& r) { return r.chi; }},
        {"chi_above_1", [](const TS& r) { return flag(r.chi > 1.0); }, Kind::boolean},
        {"L_T", [](const TS& r) { return r.L_T; }},
        {"R", [](const TS& r) { return r.R; }},
        {"delta_f", [](const TS& r) { return r.delta_f; }},
        {"delta_f_below_table", [](const TS& r) { return flag(r.delta_f_below_table); }, Kind::boolean},
        {"residual", [](const TS& r) { return r.residual; }},
        {"iterations", [](const TS& r) { return double(r.iterations); }, Kind::integer}};
    return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) {
      const th::ClosureParams p = cs.at(in);
      const TS r = th::solve_tabulated_closure(in[0], p, P, o);
      require_converged(r.converged, [&] { return "Eq. 7 closure at " + th::detail::point(in[0], p); }, r.residual);
      return r;
    });
  }
  static const std::vector<Column<CS>> cols{
      {"s", [](const CS& r) { return r.s; }},
      {"chi", [](const CS& r) { return r.chi; }},
      {"chi_above_1", [](const CS& r) { return flag(r.chi > 1.0); }, Kind::boolean},
      {"L_T", [](const CS& r) { return r.L_T; }},
      {"R", [](const CS& r) { return r.R; }},
      {"delta_f", [](const CS& r) { return r.delta_f; }},
      {"residual", [](const CS& r) { return r.residual; }},
      {"iterations", [](const CS& r) { return double(r.iterations); }, Kind::integer}};
  return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) {
    const th::ClosureParams p = cs.at(in);
    const CS r = th::solve_closure(in[0], p, o);
    require_converged(r.converged, [&] { return "closure at " + th::detail::point(in[0], p); }, r.residual);
    return r;
  });
}

// ---- Eq. 7's right side on a tabulated P(x) ---------------------------------------------
py::dict sliding_excess(const py::args& args, const py::kwargs& kwargs) {
  static const Spec spec{{"delta_f", std::nullopt, "force scale delta_f of Eq. 6 [p D], in [0, the table's last edge]"}};
  const Arguments a = parse("sliding_excess", spec, {{"pdf", py::none(), "P(x) (required)"}}, args, kwargs);
  if (a.option("pdf").is_none()) throw ConfigError("pdf", "required by gouge.theory.sliding_excess");
  const th::TabulatedPdf P = tabulated_pdf(a.option("pdf"));
  struct Excess {
    double value;
  };
  static const std::vector<Column<Excess>> cols{{"chi_excess", [](const Excess& e) { return e.value; }}};
  return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) { return Excess{th::eq7_sliding_excess(P, in[0])}; });
}

// ---- finite size ------------------------------------------------------------------------
const Spec& finite_size_spec() {
  static const Spec s{{"I", std::nullopt, "inertial number, > 0"},
                      Delta_param,
                      {"Q", 1.0, "quality factor, > 0"},
                      {"theta_s", -1.0 / 3.0, "exponent theta_s, in (-1, 0)"},
                      {"chi_c", 0.01, "plateau chi(I -> 0), [0, 1) (the CLI's default)"},
                      {"C", 1.0, "prefactor of Eq. A.2, > 0"}};
  return s;
}

using FS = th::FiniteSizeSolution;

py::dict finite_size(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("finite_size", finite_size_spec(), solver_options() + Options{law_option()}, args, kwargs);
  const th::SolverOptions o = a.solver();
  const th::ContactLaw law = th::parse_contact_law("law", a.text("law").c_str());
  static const std::vector<Column<FS>> cols{
      {"s", [](const FS& r) { return r.s; }},
      {"chi", [](const FS& r) { return r.chi; }},
      {"chi_above_1", [](const FS& r) { return flag(r.chi > 1.0); }, Kind::boolean},
      {"residual", [](const FS& r) { return r.residual; }},
      {"iterations", [](const FS& r) { return double(r.iterations); }, Kind::integer}};
  return Broadcast(a.inputs).map(a.select(cols), [&o, law](const double* in) {
    const th::FiniteSizeParams p{in[1], in[2], in[3], in[4], in[5], law};
    const FS r = th::solve_finite_size(in[0], p, o);
    require_converged(r.converged, [&] { return fmt::format("finite-size at I={:g}", in[0]); }, r.residual);
    return r;
  });
}

// ---- external noise ---------------------------------------------------------------------
const Param C_ext_param{"C_ext", 1.0, "prefactor of R_ext = C_ext V^2/Delta^2, > 0"};

const Spec& noise_spec() {
  static const Spec s =
      Spec{{"I", std::nullopt, "inertial number, > 0"}, Delta_param} + closure_spec() +
      Spec{{"V", 1e-6, "external noise amplitude V = sqrt(E_e/(k_n D^2/2)), >= 0 (the CLI's default)"}, C_ext_param};
  return s;
}

struct NoisePoint {
  th::NoiseSolution r;
  bool dagger_defined;  // I† is defined with the χ_c = 0 closure (as the CLI's I_dagger_defined)
  double I_dagger;
};

py::dict noise(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("noise", noise_spec(), solver_options() + Options{law_option()}, args, kwargs);
  const th::SolverOptions o = a.solver();
  const ClosureSlots cs(a);
  const std::size_t iV = a.slot("V"), iC = a.slot("C_ext");
  using N = NoisePoint;
  static const std::vector<Column<N>> cols{
      {"s", [](const N& n) { return n.r.s; }},
      {"R_tot", [](const N& n) { return n.r.R_tot; }},
      {"R", [](const N& n) { return n.r.R; }},
      {"R_ext", [](const N& n) { return n.r.R_ext; }},
      {"chi", [](const N& n) { return n.r.chi; }},
      {"chi_above_1", [](const N& n) { return flag(n.r.chi > 1.0); }, Kind::boolean},
      {"L_T", [](const N& n) { return n.r.L_T; }},
      {"delta_f", [](const N& n) { return n.r.delta_f; }},
      {"I_dagger_defined", [](const N& n) { return flag(n.dagger_defined); }, Kind::boolean},
      {"I_dagger", [](const N& n) { return n.I_dagger; }},
      {"residual", [](const N& n) { return n.r.residual; }},
      {"iterations", [](const N& n) { return double(n.r.iterations); }, Kind::integer}};
  return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) {
    th::NoiseParams n;
    n.closure = cs.at(in);
    n.V = in[iV];
    n.C_ext = in[iC];
    const th::NoiseSolution r = th::solve_external_noise(in[0], n, o);
    require_converged(r.converged, [&] { return "noise at " + th::detail::point(in[0], n.closure); }, r.residual);
    const bool dagger = n.closure.chi_c == 0.0;
    return NoisePoint{r, dagger, dagger ? th::crossover_inertial_number(n) : 0.0};
  });
}

// ---- yield threshold --------------------------------------------------------------------
const Param mu_c_param{"mu_c", friction_defaults.mu_c, "mu_c of Eq. 2, > 0"};

const Spec& yield_spec() {
  static const Spec s = Spec{{"delta_mu", std::nullopt, "mu_c - mu of the static state, in (0, mu_c)"}, Delta_param} +
                        closure_spec() + Spec{C_ext_param, mu_c_param, {"b", 0.3, "b of g = 1 - b chi, > 0"}};
  return s;
}

using YT = th::YieldThreshold;

py::dict yield_threshold(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("yield_threshold", yield_spec(), {law_option()}, args, kwargs);
  const ClosureSlots cs(a);
  const std::size_t iC = a.slot("C_ext"), imu = a.slot("mu_c"), ib = a.slot("b");
  static const std::vector<Column<YT>> cols{
      {"flows_without_noise", [](const YT& y) { return flag(y.flows_without_noise); }, Kind::boolean},
      {"V_yield", [](const YT& y) { return y.V; }},
      {"log10_V_yield", [](const YT& y) { return y.log10_V; }},
      {"chi_yield", [](const YT& y) { return y.chi; }}};
  return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) {
    th::NoiseParams n;
    n.closure = cs.at(in);
    n.C_ext = in[iC];
    return th::yield_threshold(in[0], in[imu], th::LinearWeakening{in[ib]}, n);
  });
}

// ---- friction law -----------------------------------------------------------------------
const Spec& law_spec() {
  static const Spec s =
      Spec{Delta_param,
           mu_c_param,
           {"c1", friction_defaults.c1, "c1 of Eq. 2, >= 0"},
           {"b", 0.3, "b of g(chi), > 0"},
           {"I1", friction_defaults.I1, "saturation I1 (saturating=True), > 0"}} +
      closure_spec() +
      Spec{{"C", 1.0, "prefactor of Eq. A.2 (chi='finite-size'), > 0"},
           {"V", 0.0, "external noise amplitude (chi='noise'), >= 0"},
           {"C_ext", 1.0, "R_ext = C_ext V^2/Delta^2 (chi='noise'), > 0"},
           {"a1", 0.0, "Eq. A.1 a1 (chi='fit'; illustrative default, not from the paper), >= 0"},
           {"a2", 1.0, "Eq. A.1 a2 (chi='fit'), >= 0"},
           {"a3", 0.4, "Eq. A.1 a3 (chi='fit'), > 0"},
           {"a4", 1.0, "Eq. A.1 a4 (chi='fit'), >= 0"}};
  return s;
}

Options law_options() {
  return Options{{"chi", py::str("closure"),
               "chi model: 'closure' (Eqs. 4, 5, 8), 'finite-size' (Eq. A.2), 'noise' (Eq. 13), 'fit' (Eq. A.1)"},
              {"g", py::str("linear"), "weakening g(chi): 'linear' 1 - b chi, 'exponential' exp(-b chi)"},
                 {"saturating", py::bool_(false), "rate term c1 I1/(1 + I1/I) instead of c1 I"},
                 law_option()} +
         solver_options();
}

// Which model parameters each chi model reads (as the CLI's check_law_flags): a parameter the
// chosen model does not use, given as a keyword, is an error rather than a silently ignored value.
const std::map<std::string, std::vector<std::string>>& model_parameters() {
  static const std::map<std::string, std::vector<std::string>> used{
      {"closure", {"Q", "theta_s", "chi_c", "C_R", "C_L", "C_chi"}},
      {"finite-size", {"Q", "theta_s", "chi_c", "C"}},
      {"noise", {"Q", "theta_s", "chi_c", "C_R", "C_L", "C_chi", "V", "C_ext"}},
      {"fit", {"a1", "a2", "a3", "a4"}}};
  return used;
}

// The law's choices, and where its parameters sit in a point's inputs.
struct Law {
  std::string chi, g;
  bool saturating = false;
  th::SolverOptions solver;
  std::size_t mu_c, c1, b, I1, C, V, C_ext, a1, a2, a3, a4;
  ClosureSlots closure;

  explicit Law(const Arguments& a)
      : chi(a.text("chi")), g(a.text("g")), saturating(a.flag("saturating")), solver(a.solver()),
        mu_c(a.slot("mu_c")), c1(a.slot("c1")), b(a.slot("b")), I1(a.slot("I1")), C(a.slot("C")), V(a.slot("V")),
        C_ext(a.slot("C_ext")), a1(a.slot("a1")), a2(a.slot("a2")), a3(a.slot("a3")), a4(a.slot("a4")),
        closure(a) {
    if (chi == "finite_size") chi = "finite-size";
    const auto& models = model_parameters();
    if (!models.count(chi)) throw ConfigError("chi", chi, "'closure', 'finite-size', 'noise' or 'fit'");
    if (g != "linear" && g != "exponential") throw ConfigError("g", g, "'linear' or 'exponential'");
    const auto& mine = models.at(chi);
    for (const char* p : {"Q", "theta_s", "chi_c", "C_R", "C_L", "C_chi", "C", "V", "C_ext", "a1", "a2", "a3", "a4"})
      if (a.given.count(p) && std::find(mine.begin(), mine.end(), p) == mine.end()) {
        std::string takes;
        for (const auto& m : mine) takes += (takes.empty() ? "" : ", ") + m;
        throw ConfigError(p, fmt::format("is not used by chi='{}' (it takes {})", chi, takes));
      }
    if (a.given.count("I1") && !saturating) throw ConfigError("I1", "is used only with saturating=True");
    // Eq. A.1 is an empirical form whose a1..a4 are fitted to runs of either law: no law enters it
    if (chi == "fit" && a.given.count("law"))
      throw ConfigError("law", "is not used by chi='fit' (Eq. A.1 has no contact law; law is used by chi='closure', "
                               "'finite-size' and 'noise')");
  }

  // As the CLI's make_law (cli/theory_command.cpp).
  th::FrictionLaw make(const double* v) const {
    const th::FrictionParams fp{v[mu_c], v[c1], saturating, v[I1]};
    const th::Weakening w = g == "linear" ? th::Weakening{th::LinearWeakening{v[b]}}
                                          : th::Weakening{th::ExponentialWeakening{v[b]}};
    const th::ClosureParams cp = closure.at(v);
    th::ChiModel model;
    if (chi == "closure") {
      model = th::ClosureChi{cp};
    } else if (chi == "finite-size") {
      model = th::FiniteSizeChi{{cp.Delta, cp.Q, cp.theta_s, cp.chi_c, v[C], cp.law}};
    } else if (chi == "noise") {
      model = th::NoiseChi{{cp, v[V], v[C_ext]}};
    } else {
      model = th::FitFormChi{{v[a1], v[a2], v[a3], v[a4]}, cp.Delta};
    }
    return th::FrictionLaw(fp, w, model, solver);
  }
};

// The law of the previous point, rebuilt only when one of its parameters changes (a sweep
// over I at fixed parameters builds one law, as the CLI does). `first`: where the law's
// parameters start in a point's inputs (they run to the end).
class LawCache {
 public:
  LawCache(const Law& law, std::size_t first, std::size_t n) : law_(law), first_(first), key_(n - first) {}
  const th::FrictionLaw& at(const double* v) {
    if (!cached_ || !std::equal(key_.begin(), key_.end(), v + first_)) {
      cached_ = std::make_unique<th::FrictionLaw>(law_.make(v));
      std::copy(v + first_, v + first_ + key_.size(), key_.begin());
    }
    return *cached_;
  }

 private:
  const Law& law_;
  std::size_t first_;
  std::vector<double> key_;
  std::unique_ptr<th::FrictionLaw> cached_;
};

const Spec& mu_spec() {
  static const Spec s = Spec{{"I", std::nullopt, "inertial number, >= 0 (0: the limit 0+)"}} + law_spec();
  return s;
}

using FP = th::FrictionPoint;

py::dict mu(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("mu", mu_spec(), law_options(), args, kwargs);
  const Law law(a);
  LawCache cache(law, 1, a.inputs.size());
  static const std::vector<Column<FP>> cols{
      {"s", [](const FP& p) { return p.s; }},
      {"chi", [](const FP& p) { return p.chi; }},
      {"chi_above_1", [](const FP& p) { return flag(p.chi > 1.0); }, Kind::boolean},
      {"g", [](const FP& p) { return p.g; }},
      {"g_negative", [](const FP& p) { return flag(p.g < 0.0); }, Kind::boolean},  // chi > 1/b: outside the model
      {"mu", [](const FP& p) { return p.mu; }},
      {"residual", [](const FP& p) { return p.residual; }},
      {"iterations", [](const FP& p) { return double(p.iterations); }, Kind::integer}};
  return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) {
    const FP p = cache.at(in).evaluate(in[0]);
    require_converged(p.converged, [&] { return fmt::format("mu at I={:g}", p.I); }, p.residual);
    return p;
  });
}

// ---- flow curve: features and extrema ----------------------------------------------------
Options flow_options() {
  return law_options() +
         Options{{"I0", py::float_(flow_defaults.I0), "reference I0 of Delta_mu_hyst = mu(I0) - mu(I*)"},
                 {"I_min", py::float_(flow_defaults.I_min), "smallest I scanned for the extrema"},
                 {"I_max", py::float_(flow_defaults.I_max), "largest I scanned for the extrema"}};
}

th::FlowCurveOptions flow_options_of(const Arguments& a) {
  th::FlowCurveOptions fo;
  fo.I0 = a.number("I0");
  fo.I_min = a.number("I_min");
  fo.I_max = a.number("I_max");
  fo.validate();
  return fo;
}

using FF = th::FlowCurveFeatures;

py::dict flow_curve(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("flow_curve", law_spec(), flow_options(), args, kwargs);
  const Law law(a);
  const th::FlowCurveOptions fo = flow_options_of(a);
  static const std::vector<Column<FF>> cols{
      {"regime", [](const FF& f) { return double(f.regime); }, Kind::integer},
      {"n_extrema", [](const FF& f) { return double(f.extrema.size()); }, Kind::integer},
      {"has_creep_maximum", [](const FF& f) { return flag(f.has_creep_maximum); }, Kind::boolean},
      {"I_barrier", [](const FF& f) { return f.I_barrier; }},
      {"mu_barrier", [](const FF& f) { return f.mu_barrier; }},
      {"has_minimum", [](const FF& f) { return flag(f.has_minimum); }, Kind::boolean},
      {"I_star", [](const FF& f) { return f.I_star; }},
      {"mu_star", [](const FF& f) { return f.mu_star; }},
      {"mu_I0", [](const FF& f) { return f.mu_I0; }},
      {"Delta_mu_hyst_defined", [](const FF& f) { return flag(f.Delta_mu_hyst_defined); }, Kind::boolean},
      {"Delta_mu_hyst", [](const FF& f) { return f.Delta_mu_hyst; }},
      {"mu_static", [](const FF& f) { return f.mu_static; }},
      {"mu_start", [](const FF& f) { return f.mu_start; }},
      {"mu_stop", [](const FF& f) { return f.mu_stop; }},
      {"mu_rest", [](const FF& f) { return f.mu_rest; }},
      {"hysteresis_width", [](const FF& f) { return f.hysteresis_width; }},
      {"has_start_jump", [](const FF& f) { return flag(f.has_start_jump); }, Kind::boolean},
      {"I_start", [](const FF& f) { return f.I_start; }},
      {"drops_to_creep", [](const FF& f) { return flag(f.drops_to_creep); }, Kind::boolean},
      {"I_drop", [](const FF& f) { return f.I_drop; }},
      {"g_negative", [](const FF& f) { return flag(f.g_negative); }, Kind::boolean},
      {"I_g_negative", [](const FF& f) { return f.I_g_negative; }}};
  return Broadcast(a.inputs).map(a.select(cols), [&](const double* in) { return th::analyze_flow_curve(law.make(in), fo); });
}

using EX = th::Extremum;

py::dict extrema(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("extrema", law_spec(), flow_options(), args, kwargs);
  const Law law(a);
  const th::FlowCurveOptions fo = flow_options_of(a);
  static const std::vector<Column<EX>> cols{
      {"kind", [](const EX& e) { return e.kind == th::ExtremumKind::maximum ? 1.0 : -1.0; }, Kind::integer},
      {"I", [](const EX& e) { return e.I; }},
      {"mu", [](const EX& e) { return e.mu; }}};
  return Broadcast(a.inputs).ragged(a.select(cols), [&](const double* in) { return th::analyze_flow_curve(law.make(in), fo).extrema; });
}

// ---- hysteresis loop --------------------------------------------------------------------
const Spec& loop_spec() {
  static const Spec s =
      Spec{{"rate", loop_defaults.rate, "|d mu_app/dt| [1/time, time in D sqrt(rho/p)], > 0"},
           {"tau", loop_defaults.tau, "relaxation time of I [time], > 0"},
           {"mu_max", loop_defaults.mu_max, "top of the ramp, > mu_min"},
           {"mu_min", loop_defaults.mu_min, "start and end of the ramp, >= 0"}} +
      law_spec();
  return s;
}
constexpr std::size_t loop_law_first = 4;  // law_spec() starts after rate, tau, mu_max, mu_min

Options loop_options() {
  return law_options() + Options{{"cycles", py::int_(loop_defaults.cycles), "number of up-down ramps"},
                                 {"ode_rel_tol", py::float_(loop_defaults.rel_tol), "Odeint relative error tolerance"},
                                 {"ode_abs_tol", py::float_(loop_defaults.abs_tol), "Odeint absolute error tolerance on I"}};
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

struct LoopPoint {
  th::LoopResult r;
  th::FlowCurveFeatures f;  // the law's flow curve: the loop's predictions
};

// One point's loop and the flow curve it is compared with.
LoopPoint loop_at(const Law& law, const th::LoopParams& base, const double* in) {
  const th::FrictionLaw l = law.make(in);
  return {th::run_hysteresis_loop(l, loop_params(in, base)), th::analyze_flow_curve(l)};
}

using LP = LoopPoint;

// As `gouge theory loop --summary` (and the trace's summary attributes).
const std::vector<Column<LP>>& loop_summary_columns() {
  static const std::vector<Column<LP>> cols{
      {"regime", [](const LP& p) { return double(p.r.regime); }, Kind::integer},
      {"mu_start", [](const LP& p) { return p.r.mu_start; }},
      {"mu_stop", [](const LP& p) { return p.r.mu_stop; }},
      {"width", [](const LP& p) { return p.r.width; }},
      {"reached_fast", [](const LP& p) { return flag(p.r.reached_fast); }, Kind::boolean},
      {"left_fast", [](const LP& p) { return flag(p.r.left_fast); }, Kind::boolean},
      {"mu_flow", [](const LP& p) { return p.r.mu_flow; }},
      {"mu_rest", [](const LP& p) { return p.r.mu_rest; }},
      {"started", [](const LP& p) { return flag(p.r.started); }, Kind::boolean},
      {"stopped", [](const LP& p) { return flag(p.r.stopped); }, Kind::boolean},
      {"I_peak", [](const LP& p) { return p.r.I_peak; }},
      {"I_u", [](const LP& p) { return p.r.I_u; }},
      {"predicted_mu_static", [](const LP& p) { return p.f.mu_static; }},
      {"predicted_mu_start", [](const LP& p) { return p.f.mu_start; }},
      {"predicted_mu_stop", [](const LP& p) { return p.f.mu_stop; }},
      {"predicted_mu_rest", [](const LP& p) { return p.f.mu_rest; }},
      {"predicted_width", [](const LP& p) { return p.f.hysteresis_width; }},
      {"g_negative", [](const LP& p) { return flag(p.r.g_negative || p.f.g_negative); }, Kind::boolean},
      {"steps", [](const LP& p) { return double(p.r.steps); }, Kind::integer},
      {"rhs_evaluations", [](const LP& p) { return double(p.r.rhs_evaluations); }, Kind::integer}};
  return cols;
}

py::dict loop_summary(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("loop_summary", loop_spec(), loop_options(), args, kwargs);
  const Law law(a);
  const th::LoopParams base = loop_options_of(a);
  return with_loop_keys(
      [&] { return Broadcast(a.inputs).map(a.select(loop_summary_columns()), [&](const double* in) { return loop_at(law, base, in); }); });
}

using LE = th::LoopEvent;

const std::vector<Column<LE>>& event_columns() {
  static const std::vector<Column<LE>> cols{
      {"event", [](const LE& e) { return double(e.kind); }, Kind::integer},
      {"cycle", [](const LE& e) { return double(e.cycle); }, Kind::integer},
      {"t", [](const LE& e) { return e.t; }},
      {"mu_app", [](const LE& e) { return e.mu_app; }}};
  return cols;
}

py::dict loop_events(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a = parse("loop_events", loop_spec(), loop_options(), args, kwargs);
  const Law law(a);
  const th::LoopParams base = loop_options_of(a);
  return with_loop_keys([&] {
    return Broadcast(a.inputs).ragged(a.select(event_columns()),
                                      [&](const double* in) { return th::run_hysteresis_loop(law.make(in), loop_params(in, base)).events; });
  });
}

py::dict loop(const py::kwargs& kwargs) {
  const Arguments a = parse("loop", loop_spec(), loop_options(), py::args(), kwargs);
  if (!a.option("columns").is_none()) throw ConfigError("columns", "gouge.theory.loop returns the whole trace; use loop_summary");
  const Law law(a);
  std::vector<double> v;
  for (const auto& [name, value] : a.inputs) {
    const auto arr = py::array_t<double, py::array::forcecast>::ensure(value);
    if (!arr || arr.ndim() != 0)
      throw ConfigError(name, "a loop trace needs single parameter values; use gouge.theory.loop_summary for arrays");
    v.push_back(*arr.data());
  }
  const th::LoopParams base = loop_options_of(a);
  const LoopPoint p = with_loop_keys([&] { return without_gil([&] { return loop_at(law, base, v.data()); }); });
  py::dict d;
  for (const auto& c : loop_summary_columns()) d[c.name] = scalar(c.get(p), c.kind);
  const auto& samples = p.r.samples;
  const std::size_t n = samples.size();
  py::array_t<double> t(n), mu_app(n), I(n);
  py::array_t<bool> flowing(n), g_negative(n);
  for (std::size_t k = 0; k < n; ++k) {
    g_negative.mutable_at(k) = samples[k].g_negative;
    t.mutable_at(k) = samples[k].t;
    mu_app.mutable_at(k) = samples[k].mu_app;
    I.mutable_at(k) = samples[k].I;
    flowing.mutable_at(k) = samples[k].flowing;
  }
  d["t"] = t;
  d["mu_app"] = mu_app;
  d["I"] = I;
  d["flowing"] = flowing;
  d["g_negative"] = g_negative;
  py::dict events;
  for (const auto& c : event_columns()) {
    std::vector<double> col;
    for (const auto& e : p.r.events) col.push_back(c.get(e));
    events[c.name] = as_kind(py::array_t<double>(static_cast<py::ssize_t>(col.size()), col.data()), c.kind);
  }
  py::list names;
  for (const auto& e : p.r.events) names.append(th::event_name(e.kind));
  events["name"] = names;
  d["events"] = events;
  return d;
}

// ---- closed forms -----------------------------------------------------------------------
using EP = th::Exponents;

py::dict exponents(const py::args& args, const py::kwargs& kwargs) {
  static const Spec spec{{"theta_s", -1.0 / 3.0, "exponent of P(x) ~ x^theta_s, in (-1, 0)"}};
  const Arguments a = parse("exponents", spec, {law_option()}, args, kwargs);
  const th::ContactLaw law = th::parse_contact_law("law", a.text("law").c_str());
  static const std::vector<Column<EP>> cols{{"alpha", [](const EP& e) { return e.alpha; }},
                                            {"gamma", [](const EP& e) { return e.gamma; }},
                                            {"beta", [](const EP& e) { return e.beta; }}};
  return Broadcast(a.inputs).map(a.select(cols), [law](const double* in) { return th::exponents(in[0], law); });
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
  struct Chi {
    double chi;
  };
  static const std::vector<Column<Chi>> cols{{"chi", [](const Chi& c) { return c.chi; }}};
  return Broadcast(a.inputs).map(a.select(cols), [](const double* in) {
    const th::ChiFitForm f{in[1], in[2], in[3], in[4]};
    f.validate();
    if (!(in[0] >= 0)) throw ConfigError("s", in[0], ">= 0");
    return Chi{f(in[0])};
  });
}

// ---- the parameter file -----------------------------------------------------------------
py::dict read_params(const py::object& path) {
  const th::io::ParamsFile f = th::io::read_params_file(path_text(path));
  py::dict entries, provenance;
  for (const auto& [k, e] : f.entries) {
    py::dict d;
    d["value"] = e.value;
    d["interval"] = e.interval ? py::object(py::make_tuple(e.interval->lo, e.interval->hi)) : py::object(py::none());
    d["confidence"] = e.confidence;
    d["source"] = e.source;
    entries[py::str(k)] = d;
  }
  for (const auto& [k, v] : f.provenance) provenance[py::str(k)] = v;
  py::dict out;
  out["entries"] = entries;
  out["provenance"] = provenance;
  return out;
}

void write_params(const py::object& path, const py::dict& entries, const py::dict& provenance) {
  th::io::ParamsFile f;
  for (auto [k, v] : entries) {
    const std::string key = py::str(k);
    th::io::ParamEntry e;
    if (PyDict_Check(v.ptr())) {
      const py::dict d = py::reinterpret_borrow<py::dict>(v);
      if (!d.contains("value")) throw ConfigError(key, "needs a 'value'");
      e.value = d["value"].cast<double>();
      if (d.contains("interval") && !d["interval"].is_none()) {
        const auto iv = d["interval"].cast<std::vector<double>>();
        if (iv.size() != 2) throw ConfigError(key + ".interval", "expected (lo, hi)");
        e.interval = th::io::ParamInterval{iv[0], iv[1]};
      }
      if (d.contains("confidence")) e.confidence = d["confidence"].cast<double>();
      if (d.contains("source")) e.source = py::str(d["source"]);
    } else {
      e.value = v.cast<double>();
    }
    f.set(key, e);  // checks the key and the ranges
  }
  for (auto [k, v] : provenance) f.provenance[py::str(k)] = py::str(v);
  th::io::write_params_file(path_text(path), f);
}

py::list param_keys() {
  py::list out;
  for (const auto& k : th::io::param_keys()) {
    py::dict d;
    d["name"] = k.name;
    d["allowed"] = k.allowed();
    d["meaning"] = k.meaning;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_theory(py::module_& outer) {
  py::module_ m = outer.def_submodule("theory", "The mean-field theory of DeGiuli & Wyart (2017), vectorised.");
  const Options solver = solver_options();
  m.def("closure", &closure,
        doc("chi, L_T, R and delta_f of the noise closure (Eqs. 4, 5, 8; delta_f = R^(1/2), Eqs. 6, 12) at\n"
            "inertial number I: R = C_R Q L_T^2 s^2, L_T = C_L/chi, chi - chi_c = C_chi/2 R^((1+theta_s)/2),\n"
            "s = I/Delta^(1/4). For chi_c = 0 the solution is the power law of Eqs. 9-12. As\n"
            "`gouge theory closure`. With pdf= (a run file's path, read_run(...)['pdf'], or a dict\n"
            "{'edges', 'density', 'below_mass'}), Eq. 8 is replaced by Eq. 7 on the tabulated P(x),\n"
            "chi - chi_c = 1/2 int_0^delta_f P(x) dx, as `gouge theory closure --pdf RUN.h5`; theta_s and\n"
            "C_chi are then not used. Dimensionless (D = rho = p = 1, so I = gammadot, Delta = 1/k_n).",
            closure_full(), solver + Options{{"pdf", py::none(), "P(x) for Eq. 7 (see above), or None"}, law_option()},
            "dict of arrays: s, chi, chi_above_1 (bool: chi > 1 is no fraction), L_T, R, delta_f,\n"
            "    residual (|ln lhs - ln rhs| of Eq. 8), iterations; with pdf also delta_f_below_table\n"
            "    (bool: C(delta_f) from the power-law extension below the first edge)")
            .c_str());
  m.def("sliding_excess", &sliding_excess,
        doc("The right side of Eq. 7, 1/2 int_0^delta_f P(x) dx, on a tabulated P(x) (pdf= as in closure):\n"
            "the sliding fraction above chi_c that a force scale delta_f [p D] releases.",
            {{"delta_f", std::nullopt, "force scale, >= 0"}}, {{"pdf", py::none(), "P(x) (required)"}},
            "dict of arrays: chi_excess")
            .c_str());
  m.def("finite_size", &finite_size,
        doc("chi from the finite-size equation (SI, Eq. A.2): chi^2 (chi - chi_c)^(2/(1+theta_s)) = C Q s^2,\n"
            "s = I/Delta^(1/4) (law='hertz': exponent 5/(3(1+theta_s))). As `gouge theory finite-size`.\n"
            "Dimensionless.",
            finite_size_spec(), solver + Options{law_option()}, "dict of arrays: s, chi, chi_above_1, residual, iterations")
            .c_str());
  m.def("noise", &noise,
        doc("The closure with external noise (Eq. 13): R_tot = R + R_ext, R_ext = C_ext V^2/Delta^2, chi from\n"
            "Eq. 8 with R_tot; I_dagger ~ V^(2+theta_s) Delta^(-7/4-theta_s) Q^(-1/2) is the crossover where\n"
            "the noiseless R equals R_ext (defined for chi_c = 0, else 0 with I_dagger_defined False).\n"
            "As `gouge theory noise`. Dimensionless.",
            noise_spec(), solver + Options{law_option()},
            "dict of arrays: s, R_tot, R, R_ext, chi, chi_above_1, L_T, delta_f, I_dagger_defined,\n"
            "    I_dagger, residual, iterations")
            .c_str());
  m.def("yield_threshold", &yield_threshold,
        doc("Noise amplitude V that makes a static packing at mu = mu_c - delta_mu flow, for g = 1 - b chi\n"
            "(end of 'External noise'; with chi_c = 0, V = C Delta delta_mu^(1/(1+theta_s))). Closed form.\n"
            "As `gouge theory noise --yield`. Dimensionless.",
            yield_spec(), {law_option()},
            "dict of arrays: flows_without_noise (bool: no noise needed, V_yield = 0), V_yield,\n"
            "    log10_V_yield, chi_yield")
            .c_str());
  m.def("mu", &mu,
        doc("The friction law, Eq. 2: mu(I) = mu_c g(chi(I)) + c1 I (or c1 I1/(1 + I1/I) when saturating),\n"
            "chi(I) from the model `chi`. As `gouge theory mu`. A model parameter the chosen `chi` does\n"
            "not use (Q with chi='fit') raises gouge.ConfigError, as the CLI does. Dimensionless.",
            mu_spec(), law_options(),
            "dict of arrays: s, chi, chi_above_1, g, g_negative (bool: g < 0, chi > 1/b), mu, residual,\n"
            "    iterations")
            .c_str());
  m.def("flow_curve", &flow_curve,
        doc("Features of the flow curve mu(I) of Eq. 2 (Fig. 1a, 1d, 6b, SI Fig. A.1) per parameter point, as a\n"
            "slow stress ramp sees them: regime (0 monotonic, 1 weakening, 2 creep; regime_names), the\n"
            "creep maximum (I_barrier, mu_barrier), the minimum (I_star, mu_star), Delta_mu_hyst =\n"
            "mu(I0) - mu(I_star) (defined when I0 < I_star), mu_static = mu(0+), mu_start, mu_stop,\n"
            "mu_rest, the loop's width mu_start - mu_stop, I_start, I_drop. As `gouge theory mu --summary`.\n"
            "Dimensionless.",
            law_spec(), flow_options(),
            "dict of arrays: regime, n_extrema (ints); has_creep_maximum, I_barrier, mu_barrier,\n"
            "    has_minimum, I_star, mu_star, mu_I0, Delta_mu_hyst_defined, Delta_mu_hyst, mu_static,\n"
            "    mu_start, mu_stop, mu_rest, hysteresis_width, has_start_jump, I_start, drops_to_creep,\n"
            "    I_drop, g_negative (bool: g < 0 somewhere the analysis looked), I_g_negative (the\n"
            "    smallest such I) (the has_/_defined/drops_ flags are bools)")
            .c_str());
  m.def("extrema", &extrema,
        doc("Every interior local extremum of the flow curve mu(I) of Eq. 2, per parameter point, as\n"
            "`gouge theory mu --extrema`: the slope's sign changes on a log grid, refined by Brent.",
            law_spec(), flow_options(),
            "dict of 1-d arrays over all extrema of all points: point (flat index of the point),\n"
            "    index (numpy.unravel_index of point in the broadcast shape), kind (+1 maximum,\n"
            "    -1 minimum), I, mu")
            .c_str());
  m.def("loop", &loop,
        doc("The hysteresis loop of Fig. 1a as dynamics, tau dI/dt = mu_app(t) - mu(I), mu_app ramped from\n"
            "mu_min to mu_max and back `cycles` times at |d mu_app/dt| = rate (Boost.Odeint, Dormand-Prince\n"
            "5(4)); events start, stop (leave/reach rest), jump_up, jump_down (reach/leave the fast branch\n"
            "across I_u = sqrt(I_barrier I*) when the flow curve has a creep branch). One parameter point\n"
            "(scalars only; loop_summary and loop_events take arrays). As `gouge theory loop`.\n"
            "Time in D sqrt(rho/p).",
            loop_spec(), loop_options(),
            "dict: t, mu_app, I, flowing, g_negative (arrays over the accepted steps, as the CLI's trace), events\n"
            "    (dict of arrays event, cycle, t, mu_app, and name: 'start', 'stop', 'jump_up',\n"
            "    'jump_down'; as --events), and the loop_summary columns as numpy scalars")
            .c_str());
  m.def("loop_summary", &loop_summary,
        doc("The hysteresis loop (see loop) per parameter point: measured mu_start, mu_stop, width and the\n"
            "flow curve's predictions. As `gouge theory loop --summary`.",
            loop_spec(), loop_options(),
            "dict of arrays: regime, mu_start, mu_stop, width, reached_fast, left_fast, mu_flow, mu_rest,\n"
            "    started, stopped, I_peak, I_u, predicted_mu_static, predicted_mu_start,\n"
            "    predicted_mu_stop, predicted_mu_rest, predicted_width, g_negative (bool: g < 0 on the\n"
            "    loop or the flow curve), steps, rhs_evaluations")
            .c_str());
  m.def("loop_events", &loop_events,
        doc("The events of the hysteresis loop (see loop) for every parameter point, as\n"
            "`gouge theory loop --events` (event 0 start, 1 stop, 2 jump_up, 3 jump_down; event_names).",
            loop_spec(), loop_options(),
            "dict of 1-d arrays over all events of all points: point, index (as in extrema), event,\n"
            "    cycle, t, mu_app")
            .c_str());
  m.def("exponents", &exponents,
        doc("The predicted exponents of Eqs. 9-12 as functions of theta_s: chi ~ s^alpha, L_T ~ s^-alpha,\n"
            "R ~ s^gamma, delta_f ~ s^beta; alpha = (1+theta_s)/(2+theta_s), gamma = 2/(2+theta_s),\n"
            "beta = 1/(2+theta_s). With law='hertz' (delta_f = (5R/4)^(3/5)): nu = 3(1+theta_s)/5,\n"
            "alpha = 2nu/(1+2nu), gamma = 2/(1+2nu), beta = (6/5)/(1+2nu) (docs/theory.md, \"Hertzian\n"
            "contacts\").",
            {{"theta_s", -1.0 / 3.0, "exponent of P(x) ~ x^theta_s, in (-1, 0)"}}, {law_option()},
            "dict of arrays: alpha, gamma, beta")
            .c_str());
  m.def("chi_fit_form", &chi_fit_form,
        doc("The SI's empirical form of chi (Eq. A.1): chi(s) = sqrt(a1 + a2 s^(2 a3)) / (1 + a4 s^a3).",
            chi_fit_form_spec(), {}, "dict of arrays: chi")
            .c_str());
  m.def("read_params", &read_params, py::arg("path"),
        "Read a theory parameter file (TOML, schema gouge-theory-params; docs/theory.md), checked as\n"
        "`--params` checks it. Returns {'entries': {key: {'value', 'interval' (lo, hi) or None,\n"
        "'confidence', 'source'}}, 'provenance': {key: text}}.");
  m.def("write_params", &write_params, py::arg("path"), py::arg("entries"), py::arg("provenance") = py::dict(),
        "Write a theory parameter file: entries {key: value or {'value', 'interval', 'confidence',\n"
        "'source'}}, provenance {key: text}. Every key and range is checked first (gouge.ConfigError);\n"
        "the file appears only when complete (temporary name, then rename).");
  m.def("param_keys", &param_keys, "The keys a theory parameter file may hold, with their ranges and meanings.");
  py::list regimes, events;
  for (auto r : {th::FlowRegime::monotonic, th::FlowRegime::weakening, th::FlowRegime::creep})
    regimes.append(th::regime_name(r));
  for (auto k : {th::LoopEventKind::start, th::LoopEventKind::stop, th::LoopEventKind::jump_up, th::LoopEventKind::jump_down})
    events.append(th::event_name(k));
  m.attr("regime_names") = py::tuple(regimes);
  m.attr("event_names") = py::tuple(events);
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
