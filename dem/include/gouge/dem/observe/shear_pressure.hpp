#pragma once
// The pressure of the shear plane, p = σ_yy (walls: σ_yy_wall, the wall load), at every
// sample whatever the [measure] switches: the pressure μ, I and Δ are defined at. Its summary
// gives the effective I and Δ at that pressure: walls, I = I_bulk (γ̇ in the bulk at the
// imposed p = 1, which ⟨σ_yy_wall⟩ equals on average by the top wall's force balance; the
// velocity profile's estimate); Lees–Edwards, I = γ̇ D̄ sqrt(ρ/⟨σ_yy⟩); Δ = ⟨p⟩/k_n (Hertz: Δ⟨p⟩^{2/3}); and the
// imposed I and Δ, exact. It also gives p_ref, the p that R and x are normalised by: the
// imposed p = 1, or at imposed volume the measured ⟨σ_yy⟩ (docs/schema.md). Units: [p].
#include <cmath>
#include <stdexcept>
#include <vector>

#include "gouge/dem/observe/stress.hpp"
#include "gouge/dem/observe/wall_stress.hpp"

namespace gouge::dem {

class ShearPressure final : public Observer {
 public:
  // walls: the rough-walls drive; p_measured: imposed volume; I, delta: the scene's imposed
  // inertial number and Δ; k_n [p]; delta_exponent a: Δ_eff = Δ ⟨p⟩^a, a = 1 the linear law's
  // ⟨p⟩/k_n, a = 2/3 Hertz (overlap at force ⟨p⟩D̄: (⟨p⟩/k_h)^{2/3})
  ShearPressure(bool walls, bool p_measured, double I, double delta, double k_n, double delta_exponent = 1)
      : walls_(walls), p_measured_(p_measured), I_(I), delta_(delta), k_n_(k_n), delta_exponent_(delta_exponent) {}
  const char* name() const override { return "shear_pressure"; }
  void sample(const Sample& x) override {
    p_.push_back(walls_ ? wall_stress(x.state).yy : virial_stress(x.state, x.contacts, x.region).yy);
  }
  void serialize(Archive& ar) override { ar.vector(p_); }
  const std::vector<double>& values() const { return p_; }
  bool p_ref_measured() const { return p_measured_; }
  double p_ref(int blocks) const {
    return p_measured_ ? function_of_means(p_, p_, blocks, [](double a, double) { return a; }).mean : 1.0;
  }
  void summarise(const SummaryContext& c, RunOutput& out) const override {
    const double I = I_, k_n = k_n_;
    Estimate I_eff;
    if (walls_) {
      const NamedEstimate* ib = nullptr;
      for (const NamedEstimate& e : out.summary) if (e.name == "I_bulk") ib = &e;
      if (!ib) throw std::logic_error("ShearPressure: the walls' I is I_bulk; register VelocityProfile first");
      I_eff = ib->value;
    } else {
      I_eff = function_of_means(p_, p_, c.blocks, [I](double a, double) { return I / std::sqrt(a); });
    }
    out.summary.push_back({"I", "1", I_eff});
    if (delta_exponent_ == 1) {
      out.summary.push_back({"Delta", "1", function_of_means(p_, p_, c.blocks, [k_n](double a, double) { return a / k_n; })});
    } else {
      const double d = delta_, x = delta_exponent_;
      out.summary.push_back({"Delta", "1", function_of_means(p_, p_, c.blocks, [d, x](double a, double) {
                               return d * std::pow(a, x);
                             })});
    }
    auto exact = [&](double v) {
      Estimate e;
      e.mean = e.half1 = e.half2 = v;
      e.samples = static_cast<std::int64_t>(p_.size());
      return e;
    };
    out.summary.push_back({"I_imposed", "1", exact(I)});  // γ̇ (walls: V/H as set)
    out.summary.push_back({"Delta_imposed", "1", exact(delta_)});
  }

 private:
  bool walls_, p_measured_;
  double I_, delta_, k_n_, delta_exponent_;
  std::vector<double> p_;
};

}  // namespace gouge::dem
