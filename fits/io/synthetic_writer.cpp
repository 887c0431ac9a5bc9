// Writer of synthetic run files in the run schema (docs/schema.md), for tests and demos.
#include <H5Cpp.h>
#include <toml++/toml.h>
#include <sstream>

#include "gouge/fits/synthetic.hpp"
#include "gouge/support/error.hpp"
#include "gouge/support/h5.hpp"

namespace gouge::fits {

namespace {

// The `scene` attribute of a run file: its "section.key" numbers and strings as TOML (what
// read_run takes the scene keys from), in the writer's key order.
std::string scene_toml(const SyntheticRun& run) {
  toml::table root;
  auto put = [&root](const std::string& full, auto value) {
    const auto dot = full.find('.');
    if (dot == std::string::npos) return;  // not a scene key
    const std::string section = full.substr(0, dot), key = full.substr(dot + 1);
    if (!root.contains(section)) root.insert(section, toml::table{});
    root[section].as_table()->insert_or_assign(key, value);
  };
  for (const auto& [k, v] : run.numbers) put(k, v);
  for (const auto& [k, v] : run.strings) put(k, v);
  std::ostringstream os;
  os << root;
  return os.str();
}

}  // namespace

void write_synthetic_run(const std::filesystem::path& file, const SyntheticRun& run) {
  try {
    h5::AtomicFile out(file);
    H5::H5File& f = out.file();
    h5::set_attr(f, "schema", run.schema);
    h5::set_attr(f, "schema_version", run.schema_version);
    h5::set_attr(f, "code_version", "synthetic");
    h5::set_attr(f, "git_describe", "synthetic");
    h5::set_attr(f, "units", "synthetic run: D = 1 (mean diameter), rho = 1, p = 1; I = gammadot");
    h5::set_attr(f, "created", "1970-01-01T00:00:00Z");
    for (const auto& [k, v] : run.numbers) h5::set_attr(f, k, v);
    for (const auto& [k, v] : run.strings) h5::set_attr(f, k, v);
    h5::set_attr(f, "scene", scene_toml(run));
    H5::Group info = f.createGroup("info");
    if (run.Q) h5::set_attr(info, "Q", *run.Q);
    H5::Group summary = f.createGroup("summary");
    for (const auto& [name, m] : run.summary) {
      H5::DataSet ds = summary.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
      ds.write(&m.value, H5::PredType::NATIVE_DOUBLE);
      h5::set_attr(ds, "error", m.error);
      h5::set_attr(ds, "error_halves", m.error_halves);
      h5::set_attr(ds, "error_blocks", m.error_blocks);
      h5::set_attr(ds, "half1", m.half1);
      h5::set_attr(ds, "half2", m.half2);
      h5::set_attr(ds, "samples", m.samples);
      h5::set_attr(ds, "blocks", std::int64_t{10});
      h5::set_attr(ds, "unit", "1");
    }
    if (run.pdf) {
      H5::Group pg = f.createGroup("pdf");
      h5::write_vector(pg, "edges", run.pdf->edges);
      h5::write_vector(pg, "density", run.pdf->density);
      std::vector<std::int64_t> counts(run.pdf->counts.begin(), run.pdf->counts.end());
      h5::write_vector(pg, "counts", counts);
      h5::set_attr(pg, "total", static_cast<std::int64_t>(run.pdf->total));
      h5::set_attr(pg, "below", static_cast<std::int64_t>(run.pdf->below));
      h5::set_attr(pg, "above", static_cast<std::int64_t>(run.pdf->above));
      h5::set_attr(pg, "variable", "x = (f_N - |f_T|/mu_p)/(p D)");
    }
    out.commit();
  } catch (const H5::Exception& e) {
    throw IoError("writing " + file.string() + ": " + e.getDetailMsg());
  }
}

}  // namespace gouge::fits
