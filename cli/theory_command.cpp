// gouge theory closure|finite-size|noise|mu|loop [--<symbol> RANGE ...] [--format csv|h5] [--out FILE]
// Every numeric flag takes a value, a list a,b,c or a range lo:hi:Nlog|Nlin; the output has one
// row per point of the Cartesian product (I varying fastest), each row carrying all its
// parameters. The physics is in gouge_theory; this file only maps flags to its structs.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "gouge/support/error.hpp"
#include "gouge/theory/external_noise.hpp"
#include "gouge/theory/finite_size.hpp"
#include "gouge/theory/flow_curve.hpp"
#include "gouge/theory/hysteresis_loop.hpp"
#include "gouge/theory/io/parameter_range.hpp"
#include "gouge/theory/io/params_file.hpp"
#include "gouge/theory/io/run_pdf.hpp"
#include "gouge/theory/tabulated_pdf.hpp"
#include "gouge/theory/io/table.hpp"
#include "gouge/theory/yield_threshold.hpp"

namespace gouge::cli {
namespace {

namespace th = gouge::theory;

// One swept parameter: flag (as typed), column/key name (the library's), its range text.
struct Param {
  std::string flag, column, text;
  std::vector<double> values;
  CLI::Option* option = nullptr;
  bool from_file = false;
};

class Grid {
 public:
  std::string law = "linear";  // --law of the closure's models (not a numeric grid column)
  void add(CLI::App* app, const std::string& flag, const std::string& column, const std::string& default_text,
           const std::string& help) {
    params_.push_back(std::make_unique<Param>(Param{flag, column, default_text, {}}));
    params_.back()->option =
        app->add_option(flag, params_.back()->text, help + " (value, list or lo:hi:Nlog|Nlin)")->capture_default_str();
  }
  // --params FILE: values for every parameter not given on the command line.
  void add_params_option(CLI::App* app) {
    app->add_option("--params", params_path_,
                    "parameter file (TOML, docs/theory.md): values for the flags not given on the command line");
  }
  // Reads --params (if given), then parses every range; ConfigError names the flag.
  void resolve() {
    if (!params_path_.empty()) {
      try {
        file_ = th::io::read_params_file(params_path_);
      } catch (const ConfigError& e) {  // names the file's key; not to be mapped to a flag
        throw ConfigError("--params", fmt::format("{}: {}", params_path_, e.what()));
      }
      for (auto& p : params_) {
        const auto v = file_.value(p->column);
        if (!v || p->option->count() > 0) continue;  // the command line wins
        p->text = fmt::format("{}", *v);
        p->from_file = true;
      }
    }
    for (auto& p : params_) p->values = th::io::parse_range(p->flag, p->text);
    // a parameter file calibrated on Hertz runs says so; --law on the command line wins
    if (const auto it = file_.provenance.find("law"); it != file_.provenance.end() && law_option_ && law_option_->count() == 0)
      law = it->second;
  }
  CLI::Option* law_option_ = nullptr;
  // A value a scalar option takes from the file when its flag was not given.
  void from_file(CLI::App* app, const std::string& flag, const std::string& key, double& value) {
    if (app->get_option(flag)->count() > 0) return;
    if (const auto v = file_.value(key)) {
      value = *v;
      scalar_from_file_.push_back(key);
    }
  }
  // The flag of `column` if it was typed on the command line ("" otherwise).
  std::string given_flag(const std::string& column) const {
    for (const auto& p : params_)
      if (p->column == column && p->option->count() > 0) return p->flag;
    return "";
  }
  bool has_column(const std::string& column) const {
    for (const auto& p : params_)
      if (p->column == column) return true;
    return false;
  }
  std::size_t size() const {
    std::size_t n = 1;
    for (const auto& p : params_) n *= p->values.size();
    return n;
  }
  // Calls f once per point; the first parameter added varies fastest.
  void for_each(const std::function<void()>& f) {
    const std::size_t n = size();
    if (n > 50'000'000) throw ConfigError("grid", fmt::format("{} points is too many (max 5e7)", n));
    std::vector<std::size_t> idx(params_.size(), 0);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t j = 0; j < params_.size(); ++j) point_[params_[j]->column] = params_[j]->values[idx[j]];
      f();
      for (std::size_t j = 0; j < params_.size(); ++j) {
        if (++idx[j] < params_[j]->values.size()) break;
        idx[j] = 0;
      }
    }
  }
  double operator[](const std::string& column) const { return point_.at(column); }
  // Flag of the first parameter given more than one value ("" if none).
  std::string first_swept() const {
    for (const auto& p : params_)
      if (p->values.size() > 1) return p->flag;
    return "";
  }
  std::vector<std::string> columns() const {
    std::vector<std::string> c;
    for (const auto& p : params_) c.push_back(p->column);
    return c;
  }
  std::vector<double> values() const {
    std::vector<double> v;
    for (const auto& p : params_) v.push_back(point_.at(p->column));
    return v;
  }
  // A library ConfigError names the library key (theta_s); report the flag the user typed.
  [[noreturn]] void rethrow_with_flag(const ConfigError& e) const {
    for (const auto& p : params_)
      if (p->column == e.key()) throw ConfigError(p->flag, e.what());
    if (e.key() == "tol") throw ConfigError("--tol", e.what());
    if (e.key() == "max_iter") throw ConfigError("--max-iter", e.what());
    throw e;
  }
  void describe(th::io::Table& t) const {
    for (const auto& p : params_) t.text_attributes.push_back({"param." + p->column, p->text});
    if (params_path_.empty()) return;
    // Which values came from the file, and which of its keys this subcommand does not take.
    std::string applied = "", unused = "";
    auto append = [](std::string& list, const std::string& k) { list += (list.empty() ? "" : ",") + k; };
    for (const auto& p : params_)
      if (p->from_file) append(applied, p->column);
    for (const auto& k : scalar_from_file_) append(applied, k);
    for (const auto& [k, e] : file_.entries) {
      bool used = has_column(k);
      for (const auto& s : scalar_from_file_) used = used || s == k;
      if (!used) append(unused, k);
    }
    t.text_attributes.push_back({"params.file", params_path_});
    t.text_attributes.push_back({"params.applied", applied});
    t.text_attributes.push_back({"params.unused", unused});
    for (const auto& [k, v] : file_.provenance) t.text_attributes.push_back({"params.provenance." + k, v});
  }

 private:
  std::vector<std::unique_ptr<Param>> params_;
  std::map<std::string, double> point_;
  std::string params_path_;
  th::io::ParamsFile file_;
  std::vector<std::string> scalar_from_file_;
};

struct OutputArgs {
  std::string format;  // csv | h5 | "" (from --out's extension)
  std::string out = "-";
};

void add_output(CLI::App* app, OutputArgs& o) {
  app->add_option("--format", o.format, "csv or h5 (default: h5 if --out ends in .h5, else csv)")
      ->check(CLI::IsMember({"csv", "h5"}));
  app->add_option("--out", o.out, "output file; '-' = standard output (CSV only)")->capture_default_str();
}

void emit(const OutputArgs& o, th::io::Table& t) {
  std::string format = o.format;
  if (format.empty()) format = std::filesystem::path(o.out).extension() == ".h5" ? "h5" : "csv";
  if (format == "h5") {
    if (o.out == "-") throw ConfigError("--out", "HDF5 output needs a file name (--out FILE.h5)");
    th::io::write_h5(o.out, t);
    return;
  }
  if (o.out == "-") {
    th::io::write_csv(std::cout, t);
    std::cout.flush();
    return;
  }
  // CSV to a file: temporary name + rename, like the HDF5 writer.
  const std::filesystem::path path(o.out), tmp(o.out + ".tmp-csv");
  try {
    {
      std::ofstream os(tmp);
      if (!os) throw IoError("cannot open '" + tmp.string() + "' for writing");
      th::io::write_csv(os, t);
    }
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

struct SolverArgs {
  double tol = 1e-12;
  int max_iter = 200;
  th::SolverOptions options() const { return {tol, max_iter}; }
};

void add_solver(CLI::App* app, SolverArgs& s) {
  app->add_option("--tol", s.tol, "root-finder tolerance in the log variable (relative error)")->capture_default_str();
  app->add_option("--max-iter", s.max_iter, "root-finder iterations before giving up")->capture_default_str();
}

void provenance(th::io::Table& t, const std::string& command, const Grid& g, const SolverArgs& s) {
  t.text_attributes.push_back({"command", "gouge theory " + command});
  g.describe(t);
  if (g.law != "linear") t.text_attributes.push_back({"law", g.law});
  t.number_attributes.push_back({"tol", s.tol});
  t.number_attributes.push_back({"max_iter", static_cast<double>(s.max_iter)});
}

void require_converged(bool converged, const std::string& what, double residual) {
  if (!converged)
    throw NumericalError(fmt::format("{}: solver did not converge (residual {:.3g}); raise --max-iter or --tol",
                                     what, residual));
}

// Prints as the double nearest −1/3, so the CLI default equals the library default exactly.
constexpr const char* theta_default = "-0.33333333333333331";

// --law: closure, noise, mu and loop (with add_closure_params) and finite-size; a parameter
// file's provenance law is its default (Grid::resolve).
void add_law_option(CLI::App* app, Grid& g) {
  g.law_option_ = app->add_option("--law", g.law,
                  "contact law of the noise force: linear (delta_f = R^(1/2), Eq. 6) or hertz (delta_f = (5R/4)^(3/5), "
                  "so chi - chi_c = C_chi/2 R^(3(1+theta_s)/5); docs/theory.md)")
      ->check(CLI::IsMember({"linear", "hertz"}))
      ->capture_default_str();
}

void add_closure_params(CLI::App* app, Grid& g) {
  g.add(app, "--Q", "Q", "1", "quality factor Q = sqrt(m k_n/eta_n^2)");
  g.add(app, "--theta-s", "theta_s", theta_default, "exponent of P(x) ~ x^theta_s, in (-1, 0)");
  g.add(app, "--chi-c", "chi_c", "0", "sliding fraction at rest without noise (finite N), [0, 1)");
  g.add(app, "--C-R", "C_R", "1", "prefactor of Eq. 4, R = C_R Q L^2 s^2");
  g.add(app, "--C-L", "C_L", "1", "prefactor of Eq. 5, L_T = C_L/chi");
  g.add(app, "--C-chi", "C_chi", "1",
        "prefactor of Eq. 8, chi - chi_c = C_chi/2 R^((1+theta_s)/2) (--law hertz: R^(3(1+theta_s)/5))");
  add_law_option(app, g);
}

th::ClosureParams closure_params(const Grid& g) {
  th::ClosureParams p;
  p.Delta = g["Delta"];
  p.Q = g["Q"];
  p.theta_s = g["theta_s"];
  p.chi_c = g["chi_c"];
  p.C_R = g["C_R"];
  p.C_L = g["C_L"];
  p.C_chi = g["C_chi"];
  p.law = th::parse_contact_law("--law", g.law.c_str());
  return p;
}

// ---- closure -------------------------------------------------------------------------
void register_closure(CLI::App* theory) {
  auto* app = theory->add_subcommand("closure", "Eqs. 4, 5, 8: chi, L_T, R, delta_f at (I, Delta, Q, theta_s, chi_c)");
  auto g = std::make_shared<Grid>();
  auto o = std::make_shared<OutputArgs>();
  auto s = std::make_shared<SolverArgs>();
  g->add(app, "--I", "I", "1e-6:1e-1:60log", "inertial number");
  g->add(app, "--Delta", "Delta", "1e-4", "contact deflection Delta = p/k_n");
  add_closure_params(app, *g);
  add_solver(app, *s);
  g->add_params_option(app);
  add_output(app, *o);
  auto pdf = std::make_shared<std::string>();
  app->add_option("--pdf", *pdf,
                  "run file (HDF5): solve with Eq. 7 on its measured P(x) (/pdf) instead of Eq. 8's power law "
                  "(--theta-s, --C-chi unused)");
  app->callback([g, o, s, pdf] {
    try {
      g->resolve();
      if (!pdf->empty()) {
        const th::TabulatedPdf P = th::io::read_run_pdf(*pdf);
        th::io::Table t("closure_pdf", {"I", "Delta", "s", "chi", "chi_above_1", "L_T", "R", "delta_f", "delta_f_below_table", "Q",
                                        "chi_c", "C_R", "C_L", "iterations", "residual"});
        g->for_each([&] {
          const th::ClosureParams p = closure_params(*g);
          const th::TabulatedClosureSolution r = th::solve_tabulated_closure((*g)["I"], p, P, s->options());
          require_converged(r.converged, "Eq. 7 closure at " + th::detail::point((*g)["I"], p), r.residual);
          t.add_row({(*g)["I"], p.Delta, r.s, r.chi, r.chi > 1.0 ? 1.0 : 0.0, r.L_T, r.R, r.delta_f, r.delta_f_below_table ? 1.0 : 0.0, p.Q,
                     p.chi_c, p.C_R, p.C_L, static_cast<double>(r.iterations), r.residual});
        });
        provenance(t, "closure --pdf", *g, *s);
        t.text_attributes.push_back({"pdf.file", *pdf});
        t.number_attributes.push_back({"pdf.below_mass", P.below_mass});
        t.number_attributes.push_back({"pdf.x_min", P.edges.front()});
        t.number_attributes.push_back({"pdf.x_max", P.edges.back()});
        emit(*o, t);
        return;
      }
      th::io::Table t("closure", {"I", "Delta", "s", "chi", "chi_above_1", "L_T", "R", "delta_f", "Q", "theta_s",
                                  "chi_c", "C_R", "C_L", "C_chi", "iterations", "residual"});
      g->for_each([&] {
        const th::ClosureParams p = closure_params(*g);
        const th::ClosureSolution r = th::solve_closure((*g)["I"], p, s->options());
        require_converged(r.converged, "closure at " + th::detail::point((*g)["I"], p), r.residual);
        t.add_row({(*g)["I"], p.Delta, r.s, r.chi, r.chi > 1.0 ? 1.0 : 0.0, r.L_T, r.R, r.delta_f, p.Q, p.theta_s,
                   p.chi_c, p.C_R, p.C_L, p.C_chi, static_cast<double>(r.iterations), r.residual});
      });
      provenance(t, "closure", *g, *s);
      emit(*o, t);
    } catch (const ConfigError& e) {
      g->rethrow_with_flag(e);
    }
  });
}

// ---- finite-size ---------------------------------------------------------------------
void register_finite_size(CLI::App* theory) {
  auto* app = theory->add_subcommand("finite-size", "Eq. A.2: chi^2 (chi - chi_c)^(2/(1+theta_s)) = C Q s^2 "
                                                    "(--law hertz: exponent 5/(3(1+theta_s)))");
  auto g = std::make_shared<Grid>();
  auto o = std::make_shared<OutputArgs>();
  auto s = std::make_shared<SolverArgs>();
  g->add(app, "--I", "I", "1e-6:1e-1:60log", "inertial number");
  g->add(app, "--Delta", "Delta", "1e-4", "contact deflection Delta = p/k_n");
  g->add(app, "--Q", "Q", "1", "quality factor");
  g->add(app, "--theta-s", "theta_s", theta_default, "exponent theta_s in (-1, 0)");
  g->add(app, "--chi-c", "chi_c", "0.01", "plateau chi(I -> 0), [0, 1)");
  g->add(app, "--C", "C", "1", "prefactor of Eq. A.2");
  add_law_option(app, *g);
  add_solver(app, *s);
  g->add_params_option(app);
  add_output(app, *o);
  app->callback([g, o, s] {
    try {
      g->resolve();
      th::io::Table t("finite_size", {"I", "Delta", "s", "chi", "chi_above_1", "Q", "theta_s", "chi_c", "C", "iterations", "residual"});
      g->for_each([&] {
        const th::FiniteSizeParams p{(*g)["Delta"], (*g)["Q"], (*g)["theta_s"], (*g)["chi_c"], (*g)["C"],
                                     th::parse_contact_law("--law", g->law.c_str())};
        const th::FiniteSizeSolution r = th::solve_finite_size((*g)["I"], p, s->options());
        require_converged(r.converged, fmt::format("finite-size at I={:g}", (*g)["I"]), r.residual);
        t.add_row({(*g)["I"], p.Delta, r.s, r.chi, r.chi > 1.0 ? 1.0 : 0.0, p.Q, p.theta_s, p.chi_c, p.C, static_cast<double>(r.iterations),
                   r.residual});
      });
      provenance(t, "finite-size", *g, *s);
      emit(*o, t);
    } catch (const ConfigError& e) {
      g->rethrow_with_flag(e);
    }
  });
}

// ---- noise ---------------------------------------------------------------------------
void register_noise(CLI::App* theory) {
  auto* app = theory->add_subcommand(
      "noise", "Eq. 13: R_tot, chi with external noise V, the crossover I-dagger; --yield: threshold V for delta_mu");
  auto g = std::make_shared<Grid>();
  auto o = std::make_shared<OutputArgs>();
  auto s = std::make_shared<SolverArgs>();
  auto yield = std::make_shared<bool>(false);
  auto delta_mu = std::make_shared<std::string>("1e-4:1e-2:9log");
  auto mu_c = std::make_shared<double>(0.2);
  auto b = std::make_shared<double>(0.3);
  g->add(app, "--I", "I", "1e-8:1e-1:71log", "inertial number (ignored with --yield)");
  g->add(app, "--Delta", "Delta", "1e-4", "contact deflection Delta = p/k_n");
  g->add(app, "--V", "V", "1e-6", "external noise amplitude V = sqrt(E_e/(k_n D^2/2)), >= 0 (ignored with --yield)");
  add_closure_params(app, *g);
  g->add(app, "--C-ext", "C_ext", "1", "prefactor of R_ext = C_ext V^2/Delta^2");
  app->add_flag("--yield", *yield, "output the yield threshold V(delta_mu) for g = 1 - b chi instead");
  app->add_option("--delta-mu", *delta_mu, "with --yield: mu_c - mu of the static state (range)")->capture_default_str();
  app->add_option("--mu-c", *mu_c, "with --yield: mu_c")->capture_default_str();
  app->add_option("--b", *b, "with --yield: b of g = 1 - b chi")->capture_default_str();
  add_solver(app, *s);
  g->add_params_option(app);
  add_output(app, *o);
  app->callback([=] {
    try {
      g->resolve();
      if (*yield) {
        g->from_file(app, "--mu-c", "mu_c", *mu_c);
        g->from_file(app, "--b", "b", *b);
        const std::vector<double> dmu = th::io::parse_range("--delta-mu", *delta_mu);
        th::io::Table t("yield", {"delta_mu", "Delta", "flows_without_noise", "V_yield", "log10_V_yield", "chi_yield",
                                  "theta_s", "chi_c", "C_chi", "C_ext", "mu_c", "b"});
        // I and V do not enter: take the first of each so the grid is not repeated.
        std::map<std::vector<double>, bool> seen;
        g->for_each([&] {
          th::NoiseParams n;
          n.closure = closure_params(*g);
          n.C_ext = (*g)["C_ext"];
          const std::vector<double> key{n.closure.Delta, n.closure.theta_s, n.closure.chi_c, n.closure.C_chi, n.C_ext,
                                        n.closure.Q, n.closure.C_R, n.closure.C_L};
          if (seen[key]) return;
          seen[key] = true;
          for (double d : dmu) {
            th::YieldThreshold y;
            try {
              y = th::yield_threshold(d, *mu_c, th::LinearWeakening{*b}, n);
            } catch (const ConfigError& e) {
              if (e.key() == "delta_mu") throw ConfigError("--delta-mu", e.what());
              if (e.key() == "mu_c") throw ConfigError("--mu-c", e.what());
              if (e.key() == "b") throw ConfigError("--b", e.what());
              throw;
            }
            t.add_row({d, n.closure.Delta, y.flows_without_noise ? 1.0 : 0.0, y.V, y.log10_V, y.chi, n.closure.theta_s,
                       n.closure.chi_c, n.closure.C_chi, n.C_ext, *mu_c, *b});
          }
        });
        provenance(t, "noise --yield", *g, *s);
        t.text_attributes.push_back({"param.delta_mu", *delta_mu});
        emit(*o, t);
        return;
      }
      th::io::Table t("noise", {"I", "Delta", "V", "s", "R_tot", "R", "R_ext", "chi", "chi_above_1", "L_T", "delta_f",
                                "I_dagger_defined", "I_dagger", "Q",
                                "theta_s", "chi_c", "C_R", "C_L", "C_chi", "C_ext", "iterations", "residual"});
      g->for_each([&] {
        th::NoiseParams n;
        n.closure = closure_params(*g);
        n.V = (*g)["V"];
        n.C_ext = (*g)["C_ext"];
        const double I = (*g)["I"];
        const th::NoiseSolution r = th::solve_external_noise(I, n, s->options());
        require_converged(r.converged, "noise at " + th::detail::point(I, n.closure), r.residual);
        const th::ClosureParams& c = n.closure;
        const bool dagger = c.chi_c == 0.0;  // I† is defined with the χ_c = 0 closure
        t.add_row({I, c.Delta, n.V, r.s, r.R_tot, r.R, r.R_ext, r.chi, r.chi > 1.0 ? 1.0 : 0.0, r.L_T, r.delta_f,
                   dagger ? 1.0 : 0.0, dagger ? th::crossover_inertial_number(n) : 0.0, c.Q, c.theta_s, c.chi_c, c.C_R, c.C_L, c.C_chi, n.C_ext,
                   static_cast<double>(r.iterations), r.residual});
      });
      provenance(t, "noise", *g, *s);
      emit(*o, t);
    } catch (const ConfigError& e) {
      g->rethrow_with_flag(e);
    }
  });
}

// ---- friction law (mu, loop) -----------------------------------------------------------
struct LawArgs {
  std::string chi = "closure";  // closure | finite-size | noise | fit
  std::string g = "linear";     // linear | exponential
  bool saturating = false;
};

void add_law(CLI::App* app, Grid& g, LawArgs& a) {
  app->add_option("--chi", a.chi, "chi model: closure (Eqs. 4,5,8), finite-size (Eq. A.2), noise (Eq. 13), fit (Eq. A.1)")
      ->check(CLI::IsMember({"closure", "finite-size", "noise", "fit"}))
      ->capture_default_str();
  app->add_option("--g", a.g, "weakening g(chi): linear 1 - b chi, exponential exp(-b chi)")
      ->check(CLI::IsMember({"linear", "exponential"}))
      ->capture_default_str();
  app->add_flag("--saturating", a.saturating, "rate term c1 I1/(1 + I1/I) instead of c1 I");
  g.add(app, "--Delta", "Delta", "1e-4", "contact deflection Delta = p/k_n");
  g.add(app, "--mu-c", "mu_c", "0.2", "mu_c of Eq. 2");
  g.add(app, "--c1", "c1", "1.4", "c1 of Eq. 2");
  g.add(app, "--b", "b", "0.3", "b of g(chi)");
  g.add(app, "--I1", "I1", "0.3", "saturation I1 (with --saturating)");
  add_closure_params(app, g);
  g.add(app, "--C", "C", "1", "prefactor of Eq. A.2 (--chi finite-size)");
  g.add(app, "--V", "V", "0", "external noise amplitude (--chi noise)");
  g.add(app, "--C-ext", "C_ext", "1", "R_ext = C_ext V^2/Delta^2 (--chi noise)");
  g.add(app, "--a1", "a1", "0", "Eq. A.1 a1 (--chi fit; illustrative default, not from the paper)");
  g.add(app, "--a2", "a2", "1", "Eq. A.1 a2 (--chi fit)");
  g.add(app, "--a3", "a3", "0.4", "Eq. A.1 a3 (--chi fit)");
  g.add(app, "--a4", "a4", "1", "Eq. A.1 a4 (--chi fit)");
}

// A flag typed on the command line that the chosen χ model (or rate term) does not use is an
// error, not a silently ignored value (e.g. --Q with --chi fit: Eq. A.1 has no Q).
void check_law_flags(const Grid& g, const LawArgs& a) {
  const std::map<std::string, std::vector<std::string>> used{
      {"closure", {"Q", "theta_s", "chi_c", "C_R", "C_L", "C_chi"}},
      {"finite-size", {"Q", "theta_s", "chi_c", "C"}},
      {"noise", {"Q", "theta_s", "chi_c", "C_R", "C_L", "C_chi", "V", "C_ext"}},
      {"fit", {"a1", "a2", "a3", "a4"}}};
  const std::vector<std::string> model_columns{"Q", "theta_s", "chi_c", "C_R", "C_L", "C_chi", "C", "V", "C_ext",
                                               "a1", "a2", "a3", "a4"};
  const auto& mine = used.at(a.chi);
  for (const auto& c : model_columns) {
    const std::string flag = g.given_flag(c);
    if (!flag.empty() && std::find(mine.begin(), mine.end(), c) == mine.end())
      throw ConfigError(flag, "is not used by --chi " + a.chi + " (it takes " + [&] {
        std::string l;
        for (const auto& m : mine) l += (l.empty() ? "" : ", ") + m;
        return l;
      }() + ")");
  }
  if (const std::string flag = g.given_flag("I1"); !flag.empty() && !a.saturating)
    throw ConfigError(flag, "is used only with --saturating");
  // Eq. A.1 is an empirical form whose a1..a4 are fitted to runs of either law: no law enters it
  if (a.chi == "fit" && g.law_option_->count() > 0)
    throw ConfigError("--law", "is not used by --chi fit (Eq. A.1 has no contact law; --law is used by --chi closure, "
                               "finite-size and noise)");
}

th::FrictionLaw make_law(const Grid& g, const LawArgs& a, const th::SolverOptions& opts) {
  th::FrictionParams fp{g["mu_c"], g["c1"], a.saturating, g["I1"]};
  const th::Weakening w = a.g == "linear" ? th::Weakening{th::LinearWeakening{g["b"]}}
                                          : th::Weakening{th::ExponentialWeakening{g["b"]}};
  th::ChiModel chi;
  const th::ClosureParams c = closure_params(g);
  if (a.chi == "closure") {
    chi = th::ClosureChi{c};
  } else if (a.chi == "finite-size") {
    chi = th::FiniteSizeChi{{c.Delta, c.Q, c.theta_s, c.chi_c, g["C"], c.law}};
  } else if (a.chi == "noise") {
    chi = th::NoiseChi{{c, g["V"], g["C_ext"]}};
  } else {
    chi = th::FitFormChi{{g["a1"], g["a2"], g["a3"], g["a4"]}, c.Delta};
  }
  return th::FrictionLaw(fp, w, chi, opts);
}

void law_attributes(th::io::Table& t, const LawArgs& a) {
  t.text_attributes.push_back({"chi_model", a.chi});
  t.text_attributes.push_back({"g", a.g});
  t.text_attributes.push_back({"saturating", a.saturating ? "true" : "false"});
}

void register_mu(CLI::App* theory) {
  auto* app = theory->add_subcommand(
      "mu", "Eq. 2: mu(I) = mu_c g(chi) + c1 I; --summary: regime, extrema, mu_start, mu_stop, width per point; --extrema: every extremum");
  auto g = std::make_shared<Grid>();
  auto o = std::make_shared<OutputArgs>();
  auto s = std::make_shared<SolverArgs>();
  auto a = std::make_shared<LawArgs>();
  auto summary = std::make_shared<bool>(false);
  auto extrema = std::make_shared<bool>(false);
  auto fc = std::make_shared<th::FlowCurveOptions>();
  g->add(app, "--I", "I", "1e-6:1e-1:60log", "inertial number (ignored with --summary)");
  add_law(app, *g, *a);
  app->add_flag("--summary", *summary, "one row of flow-curve features per point instead of the curve");
  app->add_flag("--extrema", *extrema, "one row per interior local extremum of mu(I) (kind +1 max, -1 min) per point")
      ->excludes("--summary");
  app->add_option("--I0", fc->I0, "with --summary/--extrema: reference I0 of Delta_mu_hyst = mu(I0) - mu(I*)")->capture_default_str();
  app->add_option("--I-min", fc->I_min, "with --summary: smallest I scanned for the minimum")->capture_default_str();
  app->add_option("--I-max", fc->I_max, "with --summary: largest I scanned for the minimum")->capture_default_str();
  add_solver(app, *s);
  g->add_params_option(app);
  add_output(app, *o);
  app->callback([=] {
    try {
      g->resolve();
      check_law_flags(*g, *a);
      std::vector<std::string> pcols = g->columns();
      pcols.erase(pcols.begin());  // I is a result column in both modes
      if (*summary || *extrema) {
        std::vector<std::string> cols =
            *extrema ? std::vector<std::string>{"kind", "I", "mu"}
                     : std::vector<std::string>{"regime",          "n_extrema",    "has_creep_maximum",
                                                "I_barrier",       "mu_barrier",   "has_minimum",
                                                "I_star",          "mu_star",      "mu_I0",
                                                "Delta_mu_hyst_defined", "Delta_mu_hyst", "mu_static",
                                                "mu_start",        "mu_stop",      "mu_rest",
                                                "hysteresis_width", "has_start_jump", "I_start",
                                                "drops_to_creep",  "I_drop",       "g_negative",
                                                "I_g_negative"};
        cols.insert(cols.end(), pcols.begin(), pcols.end());
        th::io::Table t(*extrema ? "extrema" : "flow_curve", cols);
        std::map<std::vector<double>, bool> seen;
        g->for_each([&] {
          std::vector<double> v = g->values();
          v.erase(v.begin());
          if (seen[v]) return;  // I does not enter the summary
          seen[v] = true;
          th::FlowCurveFeatures f;
          try {
            f = th::analyze_flow_curve(make_law(*g, *a, s->options()), *fc);
          } catch (const ConfigError& e) {
            if (e.key() == "I0") throw ConfigError("--I0", e.what());
            if (e.key() == "I_min") throw ConfigError("--I-min", e.what());
            if (e.key() == "I_max") throw ConfigError("--I-max", e.what());
            throw;
          }
          auto flag = [](bool b) { return b ? 1.0 : 0.0; };
          if (*extrema) {
            for (const th::Extremum& e : f.extrema) {
              std::vector<double> row{e.kind == th::ExtremumKind::maximum ? 1.0 : -1.0, e.I, e.mu};
              row.insert(row.end(), v.begin(), v.end());
              t.add_row(row);
            }
            return;
          }
          std::vector<double> row{static_cast<double>(f.regime),
                                  static_cast<double>(f.extrema.size()),
                                  flag(f.has_creep_maximum),
                                  f.I_barrier,
                                  f.mu_barrier,
                                  flag(f.has_minimum),
                                  f.I_star,
                                  f.mu_star,
                                  f.mu_I0,
                                  flag(f.Delta_mu_hyst_defined),
                                  f.Delta_mu_hyst,
                                  f.mu_static,
                                  f.mu_start,
                                  f.mu_stop,
                                  f.mu_rest,
                                  f.hysteresis_width,
                                  flag(f.has_start_jump),
                                  f.I_start,
                                  flag(f.drops_to_creep),
                                  f.I_drop,
                                  flag(f.g_negative),
                                  f.I_g_negative};
          row.insert(row.end(), v.begin(), v.end());
          t.add_row(row);
        });
        provenance(t, *extrema ? "mu --extrema" : "mu --summary", *g, *s);
        law_attributes(t, *a);
        t.number_attributes.push_back({"I0", fc->I0});
        t.number_attributes.push_back({"I_min", fc->I_min});
        t.number_attributes.push_back({"I_max", fc->I_max});
        emit(*o, t);
        return;
      }
      std::vector<std::string> cols{"I", "s", "chi", "chi_above_1", "g", "g_negative", "mu"};
      cols.insert(cols.end(), pcols.begin(), pcols.end());
      cols.push_back("iterations");
      cols.push_back("residual");
      th::io::Table t("mu", cols);
      std::unique_ptr<th::FrictionLaw> law;
      std::vector<double> law_key;
      g->for_each([&] {
        std::vector<double> v = g->values();
        v.erase(v.begin());
        if (!law || v != law_key) {
          law = std::make_unique<th::FrictionLaw>(make_law(*g, *a, s->options()));
          law_key = v;
        }
        const th::FrictionPoint p = law->evaluate((*g)["I"]);
        require_converged(p.converged, fmt::format("mu at I={:g}", p.I), p.residual);
        // g < 0 (χ > 1/b for g = 1 − bχ): a negative static friction, outside the model's
        // meaning; solved as written and flagged, never silently passed on.
        std::vector<double> row{p.I, p.s, p.chi, p.chi > 1.0 ? 1.0 : 0.0, p.g, p.g < 0.0 ? 1.0 : 0.0, p.mu};
        row.insert(row.end(), v.begin(), v.end());
        row.push_back(static_cast<double>(p.iterations));
        row.push_back(p.residual);
        t.add_row(row);
      });
      provenance(t, "mu", *g, *s);
      law_attributes(t, *a);
      emit(*o, t);
    } catch (const ConfigError& e) {
      g->rethrow_with_flag(e);
    }
  });
}

void register_loop(CLI::App* theory) {
  auto* app = theory->add_subcommand(
      "loop", "Fig. 1a as dynamics: ramp mu_app up and down, tau dI/dt = mu_app - mu(I); trace or --summary");
  auto g = std::make_shared<Grid>();
  auto o = std::make_shared<OutputArgs>();
  auto s = std::make_shared<SolverArgs>();
  auto a = std::make_shared<LawArgs>();
  auto summary = std::make_shared<bool>(false);
  auto events = std::make_shared<bool>(false);
  auto cycles = std::make_shared<int>(1);
  auto ode_rel = std::make_shared<double>(1e-9);
  auto ode_abs = std::make_shared<double>(1e-12);
  g->add(app, "--rate", "rate", "1e-5", "|d mu_app/dt| [1/time, time in D sqrt(rho/p)]");
  g->add(app, "--tau", "tau", "1", "relaxation time of I [time]");
  g->add(app, "--mu-max", "mu_max", "0.3", "top of the ramp");
  g->add(app, "--mu-min", "mu_min", "0", "start and end of the ramp");
  add_law(app, *g, *a);
  app->add_option("--cycles", *cycles, "number of up-down ramps")->capture_default_str();
  app->add_option("--ode-rel-tol", *ode_rel, "Odeint relative error tolerance")->capture_default_str();
  app->add_option("--ode-abs-tol", *ode_abs, "Odeint absolute error tolerance on I")->capture_default_str();
  app->add_flag("--summary", *summary, "one row per parameter point: measured and predicted mu_start, mu_stop, width");
  app->add_flag("--events", *events,
                "one row per event (0 start, 1 stop, 2 jump_up, 3 jump_down) instead of the trace")
      ->excludes("--summary");
  add_solver(app, *s);
  g->add_params_option(app);
  add_output(app, *o);
  app->callback([=] {
    try {
      g->resolve();
      check_law_flags(*g, *a);
      const std::vector<std::string> pcols = g->columns();
      std::vector<std::string> cols;
      if (*summary) {
        cols = {"regime",          "mu_start",           "mu_stop",           "width",
                "reached_fast",    "left_fast",          "mu_flow",           "mu_rest",
                "started",         "stopped",            "I_peak",            "predicted_mu_static",
                "predicted_mu_start", "predicted_mu_stop", "predicted_mu_rest", "predicted_width",
                "g_negative",         "steps"};
      } else {
        if (const std::string swept = g->first_swept(); !swept.empty())
          throw ConfigError(swept, "a loop trace needs single parameter values; use --summary for sweeps");
        cols = *events ? std::vector<std::string>{"event", "cycle", "t", "mu_app"}
                       : std::vector<std::string>{"t", "mu_app", "I", "flowing", "g_negative"};
      }
      cols.insert(cols.end(), pcols.begin(), pcols.end());
      th::io::Table t(*summary ? "loop_summary" : (*events ? "loop_events" : "loop"), cols);
      std::vector<std::pair<std::string, double>> summary_attrs;
      g->for_each([&] {
        const th::FrictionLaw law = make_law(*g, *a, s->options());
        th::LoopParams lp;
        lp.rate = (*g)["rate"];
        lp.tau = (*g)["tau"];
        lp.mu_max = (*g)["mu_max"];
        lp.mu_min = (*g)["mu_min"];
        lp.cycles = *cycles;
        lp.rel_tol = *ode_rel;
        lp.abs_tol = *ode_abs;
        const th::LoopResult r = th::run_hysteresis_loop(law, lp);
        const th::FlowCurveFeatures f = th::analyze_flow_curve(law);
        const std::vector<double> v = g->values();
        auto flag = [](bool b) { return b ? 1.0 : 0.0; };
        if (*summary) {
          std::vector<double> row{static_cast<double>(r.regime), r.mu_start,  r.mu_stop,   r.width,
                                  flag(r.reached_fast),          flag(r.left_fast), r.mu_flow, r.mu_rest,
                                  flag(r.started),               flag(r.stopped),   r.I_peak,  f.mu_static,
                                  f.mu_start,                    f.mu_stop,         f.mu_rest, f.hysteresis_width,
                                  flag(r.g_negative || f.g_negative), static_cast<double>(r.steps)};
          row.insert(row.end(), v.begin(), v.end());
          t.add_row(row);
          return;
        }
        if (*events) {
          for (const th::LoopEvent& e : r.events) {
            std::vector<double> row{static_cast<double>(e.kind), static_cast<double>(e.cycle), e.t, e.mu_app};
            row.insert(row.end(), v.begin(), v.end());
            t.add_row(row);
          }
        } else {
          for (const th::LoopSample& smp : r.samples) {
            std::vector<double> row{smp.t, smp.mu_app, smp.I, smp.flowing ? 1.0 : 0.0, smp.g_negative ? 1.0 : 0.0};
            row.insert(row.end(), v.begin(), v.end());
            t.add_row(row);
          }
        }
        summary_attrs = {{"regime", static_cast<double>(r.regime)},
                         {"mu_start", r.mu_start},
                         {"mu_stop", r.mu_stop},
                         {"width", r.width},
                         {"reached_fast", flag(r.reached_fast)},
                         {"left_fast", flag(r.left_fast)},
                         {"mu_flow", r.mu_flow},
                         {"mu_rest", r.mu_rest},
                         {"started", flag(r.started)},
                         {"stopped", flag(r.stopped)},
                         {"I_peak", r.I_peak},
                         {"I_u", r.I_u},
                         {"predicted_mu_static", f.mu_static},
                         {"predicted_mu_start", f.mu_start},
                         {"predicted_mu_stop", f.mu_stop},
                         {"predicted_mu_rest", f.mu_rest},
                         {"predicted_width", f.hysteresis_width},
                         {"g_negative", flag(r.g_negative || f.g_negative)},
                         {"steps", static_cast<double>(r.steps)}};
      });
      provenance(t, *summary ? "loop --summary" : (*events ? "loop --events" : "loop"), *g, *s);
      law_attributes(t, *a);
      t.number_attributes.push_back({"cycles", static_cast<double>(*cycles)});
      t.number_attributes.push_back({"ode_rel_tol", *ode_rel});
      t.number_attributes.push_back({"ode_abs_tol", *ode_abs});
      for (const auto& kv : summary_attrs) t.number_attributes.push_back(kv);
      emit(*o, t);
    } catch (const ConfigError& e) {
      if (e.key() == "cycles") throw ConfigError("--cycles", e.what());
      if (e.key() == "rel_tol") throw ConfigError("--ode-rel-tol", e.what());
      if (e.key() == "abs_tol") throw ConfigError("--ode-abs-tol", e.what());
      g->rethrow_with_flag(e);
    }
  });
}

}  // namespace

void register_theory(CLI::App& app) {
  auto* theory = app.add_subcommand(
      "theory", "mean-field theory of DeGiuli & Wyart (2017): closure, finite-size, noise, mu(I), hysteresis loop");
  theory->require_subcommand(1);
  register_closure(theory);
  register_finite_size(theory);
  register_noise(theory);
  register_mu(theory);
  register_loop(theory);
}

}  // namespace gouge::cli
