#pragma once
// A checkpoint of a run is exactly
//   {RunState, drive state, protocol cursor, phase members, the run's counters,
//    observer accumulators, RNG states}
// in this order: serialize_checkpoint below is the one function that writes and reads it.
//  - RunState (state.hpp, serialize in run/archive.hpp): particles, box, pair list, counters;
//  - drive state (boundary/, serialize_drive): walls, Lees–Edwards offset, barostat;
//  - protocol cursor and phase members (run/protocol.hpp): where the protocol is, what each
//    phase carries from one event to the next;
//  - the run's counters: step counts of the finished phases, timers (run_shear's RunContext);
//  - observer accumulators (observe/observers.hpp): each observer's serialize();
//  - RNG states: the bulk forcing's generator (boundary/bulk_forcing.hpp), saved with the
//    drive's bytes; otherwise the run draws random numbers only while it places the disks,
//    before the first step.
// A resumed run's output is bit-identical to that of an uninterrupted run
// (tests/system/cli_checkpoint.cpp, tests/system/dem_checkpoint.cpp).
#include <type_traits>

#include "gouge/dem/observe/observers.hpp"
#include "gouge/dem/run/archive.hpp"
#include "gouge/dem/run/checkpoint_control.hpp"
#include "gouge/dem/run/protocol.hpp"

namespace gouge::dem {

// The drive's state (boundary/: wall positions and velocities, the Lees–Edwards offset, the
// barostat's settings; later a stress schedule or a forcing RNG): a drive with a member
// serialize(Archive&) says what it holds; a plain one (trivially copyable, as both drives
// today) is saved as its bytes.
template <class D>
void serialize_drive(Archive& ar, D& drive) {
  ar.tag(0x44524956);  // "DRIV"
  if constexpr (requires { drive.serialize(ar); }) {
    drive.serialize(ar);
  } else {
    static_assert(std::is_trivially_copyable_v<D>, "a drive that is not trivially copyable needs serialize(Archive&)");
    ar.value(drive);
  }
}

// The whole checkpoint (see the top of this file). `counters(ar)` saves or restores the run's
// counters. Throws CheckpointError when loading bytes that do not fit.
template <class D, class Sim, class Counters>
void serialize_checkpoint(Archive& ar, RunState& state, D& drive, Cursor& cursor, PhaseList<Sim>& phases,
                          Counters&& counters, Observers& observers) {
  serialize(ar, state);
  serialize_drive(ar, drive);
  ar.tag(0x43555253);  // "CURS"
  ar.value(cursor);
  if (ar.loading() && cursor.phase >= phases.size()) throw CheckpointError("checkpoint's protocol cursor is past the end");
  for (auto& p : phases) p->serialize(ar);
  counters(ar);
  observers.serialize(ar);
  // RNG states: none (see above)
  ar.tag(0x454e4421);  // "END!"
  if (ar.loading() && !ar.at_end()) throw CheckpointError("checkpoint has trailing bytes");
}

}  // namespace gouge::dem
