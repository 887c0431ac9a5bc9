// The observers of a run, registered once: each line one observer, in the order its series and
// estimates appear in the run file (docs/schema.md). A new observable is a header in
// include/gouge/dem/observe/ and one line here (docs/design.md, "Observers").
#include "gouge/dem/observe/observers.hpp"

#include "gouge/dem/run_plan.hpp"

#include "gouge/dem/observe/box_height.hpp"
#include "gouge/dem/observe/contact_count.hpp"
#include "gouge/dem/observe/coordination.hpp"
#include "gouge/dem/observe/noise.hpp"
#include "gouge/dem/observe/packing_fraction.hpp"
#include "gouge/dem/observe/pdf_x.hpp"
#include "gouge/dem/observe/shear_pressure.hpp"
#include "gouge/dem/observe/sliding_fraction.hpp"
#include "gouge/dem/observe/sliding_velocity.hpp"
#include "gouge/dem/observe/snapshots.hpp"
#include "gouge/dem/observe/strain_clock.hpp"
#include "gouge/dem/observe/stress_schedule.hpp"
#include "gouge/dem/observe/stress.hpp"
#include "gouge/dem/observe/velocity_profile.hpp"
#include "gouge/dem/observe/wall_gap.hpp"
#include "gouge/dem/observe/wall_stress.hpp"

namespace gouge::dem {

Observers make_observers(const Scene& sc, const ObservedRun& run) {
  const MeasureConfig& M = sc.measure;
  if (sc.drive.mode == DriveMode::stress_walls) {
    // the stress schedule: its series and flow events, and the structure along it (no γ̇ is
    // imposed, so nothing normalised by it: no L_T, R, P(x), profile; docs/schema.md)
    Observers o;
    o.add(std::make_unique<StrainClock>());
    o.add(std::make_unique<StressSchedule>(sc.stress.I_threshold, sc.stress.persist, sc.stress.I_max));
    if (M.structure) o.add(std::make_unique<PackingFraction>(run.disk_area));
    if (M.structure) o.add(std::make_unique<Coordination>());
    if (M.chi) o.add(std::make_unique<SlidingFraction>());
    o.add(std::make_unique<ContactCount>());
    return o;
  }
  const bool walls = run.walls;
  const bool pressure_le = !walls && sc.drive.control == Control::pressure;
  const bool p_measured = !walls && sc.drive.control == Control::volume;  // LE at imposed volume
  Observers o;
  o.add(std::make_unique<StrainClock>());
  if (M.stress) o.add(std::make_unique<Stress>());
  if (M.stress && walls) o.add(std::make_unique<WallStress>());
  if (walls) o.add(std::make_unique<WallGap>());
  if (pressure_le) o.add(std::make_unique<BoxHeight>());
  if (M.structure) o.add(std::make_unique<PackingFraction>(run.disk_area));
  if (M.structure) o.add(std::make_unique<Coordination>());
  if (M.chi) o.add(std::make_unique<SlidingFraction>());
  if (M.sliding_velocity) o.add(std::make_unique<SlidingVelocity>());
  if (M.noise) o.add(std::make_unique<Noise>(run.k_n, sc.contact.delta, p_measured));
  o.add(std::make_unique<ContactCount>());
  if (M.pdf_x && run.frictional) o.add(std::make_unique<PdfX>(M.pdf_bins, M.pdf_x_min, M.pdf_x_max));
  o.add(std::make_unique<VelocityProfile>(walls, M.profile, M.profile_bins, M.blocks, sc.drive.inertial_number));
  if (sc.snapshot.count > 0 && run.snapshots)
    o.add(std::make_unique<Snapshots>(sc.snapshot.count, plan_run(sc).samples, run.snapshots));
  o.add_shear_pressure(std::make_unique<ShearPressure>(walls, p_measured, sc.drive.inertial_number, sc.contact.delta, run.k_n,
                                                       run.delta_exponent));
  return o;
}

}  // namespace gouge::dem
