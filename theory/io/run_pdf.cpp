#include "gouge/theory/io/run_pdf.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include "gouge/support/error.hpp"
#include "gouge/support/h5.hpp"

namespace gouge::theory::io {

TabulatedPdf read_run_pdf(const std::filesystem::path& run_file) {
  TabulatedPdf P;
  try {
    H5::Exception::dontPrint();
    H5::H5File f(run_file.string(), H5F_ACC_RDONLY);
    if (!f.nameExists("/pdf"))
      throw IoError(fmt::format("{}: no /pdf group (measure.pdf_x off, or mu_p = 0)", run_file.string()));
    H5::Group g = f.openGroup("/pdf");
    P.edges = h5::read_vector(g, "edges");
    P.density = h5::read_vector(g, "density");
    const double total = h5::get_attr_double(g, "total");
    const double below = h5::get_attr_double(g, "below");
    if (!(total > 0.0)) throw IoError(fmt::format("{}: /pdf has total = {:g} contacts", run_file.string(), total));
    P.below_mass = below / total;
  } catch (const H5::Exception& e) {
    throw IoError(fmt::format("cannot read /pdf of '{}': {}", run_file.string(), e.getDetailMsg()));
  }
  try {
    P.validate();
  } catch (const ConfigError& e) {
    throw IoError(fmt::format("{}: /pdf is not a valid P(x): {}", run_file.string(), e.what()));
  }
  return P;
}

}  // namespace gouge::theory::io
