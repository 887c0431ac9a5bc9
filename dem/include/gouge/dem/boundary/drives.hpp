#pragma once
// The drives a scene can choose (drive.mode), one line each; run_shear instantiates the run
// for the one the scene names (src/shear.cpp, dispatch). A new drive: a file in this
// directory with the Drive concept's members, a line here, its drive.mode in
// io/scene_toml.cpp and a line in run_shear (docs/design.md, "Adding a drive").
#include <variant>

#include "gouge/dem/boundary/bulk_forcing.hpp"
#include "gouge/dem/boundary/lees_edwards.hpp"
#include "gouge/dem/boundary/rough_walls.hpp"
#include "gouge/dem/boundary/stress_walls.hpp"
#include "gouge/dem/boundary/wall_vibration.hpp"

namespace gouge::dem {

using AnyDrive = std::variant<RoughWalls, LeesEdwards, StressWalls, Forced<RoughWalls>, Forced<LeesEdwards>,
                               Forced<StressWalls>, Vibrated<RoughWalls>, Vibrated<StressWalls>>;

}  // namespace gouge::dem
