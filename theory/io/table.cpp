#include "gouge/theory/io/table.hpp"

#include <ostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "gouge/support/error.hpp"
#include "gouge/support/h5.hpp"

namespace gouge::theory::io {

Table::Table(std::string table_name, std::vector<std::string> column_names)
    : name(std::move(table_name)), columns(std::move(column_names)), data(columns.size()) {}

void Table::add_row(const std::vector<double>& row) {
  if (row.size() != columns.size())
    throw IoError(fmt::format("table '{}': row has {} values for {} columns", name, row.size(), columns.size()));
  for (std::size_t c = 0; c < row.size(); ++c) data[c].push_back(row[c]);
}

std::string column_description(const std::string& c) {
  static const std::pair<const char*, const char*> known[] = {
      {"I", "inertial number I = gammadot D sqrt(rho/p)"},
      {"Delta", "Delta = p/k_n, typical contact deflection over D"},
      {"Q", "bare quality factor sqrt(m k_n/eta_n^2)"},
      {"theta_s", "exponent of P(x) ~ x^theta_s"},
      {"chi_c", "sliding fraction at rest without noise (finite N)"},
      {"C_R", "prefactor of Eq. 4"},
      {"C_L", "prefactor of Eq. 5"},
      {"C_chi", "prefactor of Eq. 8"},
      {"C", "prefactor of Eq. A.2"},
      {"C_ext", "prefactor of R_ext = C_ext V^2/Delta^2"},
      {"s", "scaling variable I/Delta^(1/4)"},
      {"chi", "fraction of sliding contacts (Eqs. 8, 9, A.1, A.2)"},
      {"L_T", "sliding velocity at sliding contacts over gammadot D (Eq. 5)"},
      {"R", "endogenous mechanical noise E_noise/E_p (Eqs. 3, 4)"},
      {"delta_f", "force fluctuation over p D^(d-1), R^(1/2) (Eqs. 6, 12; R_tot^(1/2) with noise)"},
      {"V", "external noise amplitude sqrt(E_e/(k_n D^2/2))"},
      {"R_tot", "total noise R + R_ext (Eq. 13)"},
      {"R_ext", "external noise C_ext V^2/Delta^2"},
      {"I_dagger", "crossover inertial number below which external noise dominates"},
      {"mu", "macroscopic friction mu(I) (Eq. 2)"},
      {"g", "weakening g(chi) of Eq. 2"},
      {"mu_c", "mu_c of Eq. 2"},
      {"c1", "c1 of Eq. 2"},
      {"b", "b of g = 1 - b chi"},
      {"I1", "saturation inertial number of the SI's delta mu"},
      {"a1", "Eq. A.1 a1"},
      {"a2", "Eq. A.1 a2"},
      {"a3", "Eq. A.1 a3"},
      {"a4", "Eq. A.1 a4"},
      {"iterations", "Brent iterations of the solve"},
      {"residual", "|ln lhs - ln rhs| of the solved equation at the result"},
      {"regime", "flow curve regime: 0 monotonic, 1 weakening (mu falls from mu(0+)), 2 creep (creep maximum, then minimum)"},
      {"n_extrema", "number of interior local extrema of mu(I)"},
      {"kind", "extremum: +1 maximum, -1 minimum"},
      {"has_creep_maximum", "1 if mu rises from mu(0+) to a creep maximum before the minimum (regime 2)"},
      {"I_barrier", "location of the creep maximum (0 unless has_creep_maximum)"},
      {"mu_barrier", "mu(I_barrier), the creep maximum (0 unless has_creep_maximum)"},
      {"has_minimum", "1 if mu(I) has the minimum a loop drops from (regimes 1, 2)"},
      {"I_star", "location of that minimum of mu(I) (0 unless has_minimum)"},
      {"mu_star", "mu(I_star) (0 unless has_minimum)"},
      {"mu_I0", "mu(I0)"},
      {"Delta_mu_hyst_defined", "1 if Delta_mu_hyst applies: a minimum with I0 < I_star"},
      {"Delta_mu_hyst", "mu(I0) - mu(I_star), the paper's depth (0 unless Delta_mu_hyst_defined; < 0 if I0 is on a creep branch below mu_star)"},
      {"mu_static", "mu(0+): a packing at rest starts to move"},
      {"mu_start", "flow curve: where a ramp up reaches the fast branch (mu_barrier in regime 2, else mu_static); loop: mu_app at that event"},
      {"mu_stop", "flow curve: mu(I_star), where a ramp down drops off the fast branch (mu_static if monotonic); loop: mu_app at that event"},
      {"mu_rest", "flow curve: where a ramp down comes back to rest, min(mu_stop, mu_static); loop: mu_app at the stop event (0 unless stopped)"},
      {"hysteresis_width", "mu_start - mu_stop: the loop's width (0 if monotonic)"},
      {"has_start_jump", "1 if the jump up at mu_start lands on the fast branch (I_start found)"},
      {"I_start", "where the jump up at mu_start lands, I > I_star (0 unless has_start_jump)"},
      {"drops_to_creep", "1 if a ramp down drops from I_star onto the creep branch (regime 2, mu_star > mu_static)"},
      {"I_drop", "where that drop lands on the creep branch (0 unless drops_to_creep)"},
      {"I_g_negative", "smallest I the flow-curve analysis evaluated with g(chi) < 0 (0 unless g_negative)"},
      {"delta_f_below_table", "1 if delta_f lies below the first edge of the tabulated P(x) (C extended as a power law)"},
      {"delta_mu", "mu_c - mu of the static state"},
      {"V_yield", "noise amplitude above which the static state yields (0 iff flows_without_noise)"},
      {"log10_V_yield", "log10 V_yield (0 iff flows_without_noise)"},
      {"flows_without_noise", "1 if the static state already yields without noise (mu_c g(chi_c) <= mu_c - delta_mu)"},
      {"chi_above_1", "1 if the scaling theory's chi exceeds 1 (not a fraction of contacts; solved as written)"},
      {"g_negative", "1 if g(chi) < 0 (chi > 1/b for g = 1 - b chi: a negative static friction; solved as written)"},
      {"I_dagger_defined", "1 if I_dagger applies: chi_c = 0 (it is defined with the chi_c = 0 closure)"},
      {"chi_yield", "sliding fraction at yield"},
      {"t", "time [D sqrt(rho/p)]"},
      {"mu_app", "applied friction (shear stress / pressure)"},
      {"flowing", "1 while I > 0"},
      {"rate", "|d mu_app/dt| [1/time]"},
      {"tau", "relaxation time of I [time]"},
      {"mu_max", "top of the ramp"},
      {"mu_min", "start and end of the ramp"},
      {"width", "mu_start - mu_stop of the loop (0 unless reached_fast and left_fast)"},
      {"reached_fast", "1 if the loop reached the fast branch (jump_up, or start without a creep branch)"},
      {"left_fast", "1 if the loop left the fast branch (jump_down, or stop without a creep branch)"},
      {"mu_flow", "mu_app when I left 0 (start event; 0 unless started)"},
      {"event", "loop event: 0 start (leaves rest), 1 stop (back to rest), 2 jump_up (creep to fast branch), 3 jump_down (fast to creep branch)"},
      {"cycle", "ramp cycle of the event, from 0"},
      {"predicted_width", "flow curve hysteresis_width"},
      {"I_peak", "largest I reached"},
      {"predicted_mu_static", "flow curve mu_static"},
      {"predicted_mu_rest", "flow curve mu_rest"},
      {"predicted_mu_start", "flow curve mu_start"},
      {"predicted_mu_stop", "flow curve mu_stop"},
      {"started", "1 if flow started"},
      {"stopped", "1 if flow stopped"},
      {"steps", "accepted ODE steps"},
  };
  for (const auto& [name, text] : known)
    if (c == name) return text;
  return "";
}

void write_csv(std::ostream& os, const Table& t) {
  std::string line;
  for (std::size_t c = 0; c < t.columns.size(); ++c) line += (c ? "," : "") + t.columns[c];
  os << line << '\n';
  for (std::size_t r = 0; r < t.rows(); ++r) {
    line.clear();
    for (std::size_t c = 0; c < t.columns.size(); ++c) line += fmt::format("{}{:.15g}", c ? "," : "", t.data[c][r]);
    os << line << '\n';
  }
  if (!os) throw IoError(fmt::format("table '{}': writing CSV failed", t.name));
}

void write_h5(const std::filesystem::path& path, const Table& t) {
  try {
    h5::AtomicFile file(path);
    H5::Group root = file.file().openGroup("/");
    h5::set_provenance(root, "gouge-theory", theory_schema_version,
                       "dimensionless: mean diameter D = 1, density rho = 1, pressure p = 1; "
                       "I = gammadot D sqrt(rho/p), Delta = p/k_n, time in D sqrt(rho/p)");
    h5::set_attr(root, "table", t.name);
    for (const auto& [k, v] : t.text_attributes) h5::set_attr(root, k, v);
    for (const auto& [k, v] : t.number_attributes) h5::set_attr(root, k, v);
    H5::Group g = file.file().createGroup("/" + t.name);
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      H5::DataSet ds = h5::write_vector(g, t.columns[c], t.data[c]);
      const std::string d = column_description(t.columns[c]);
      if (!d.empty()) h5::set_attr(ds, "description", d);
    }
    file.commit();
  } catch (const H5::Exception& e) {
    throw IoError(fmt::format("writing '{}': HDF5: {}", path.string(), e.getDetailMsg()));
  }
}

}  // namespace gouge::theory::io
