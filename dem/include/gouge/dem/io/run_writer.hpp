#pragma once
// Writes one run (scene + RunOutput) as the HDF5 file of docs/schema.md. The file appears
// under `path` only when complete (temporary name, then rename).
#include <string>

#include "gouge/dem/run_output.hpp"
#include "gouge/dem/scene.hpp"

namespace gouge::dem::io {

inline constexpr int run_schema_version = 2;

void write_run(const std::string& path, const Scene& scene, const RunOutput& out);

}  // namespace gouge::dem::io
