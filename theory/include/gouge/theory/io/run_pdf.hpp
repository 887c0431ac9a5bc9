#pragma once
// Reads the measured P(x) of a run file (`/pdf`: `edges`, `density`, attributes `total`,
// `below`; docs/schema.md) into a TabulatedPdf for Eq. 7: below_mass = below/total.
// IoError if the file cannot be read or has no `/pdf` group (μ_p = 0, or measure.pdf_x off).
#include <filesystem>

#include "gouge/theory/tabulated_pdf.hpp"

namespace gouge::theory::io {

TabulatedPdf read_run_pdf(const std::filesystem::path& run_file);

}  // namespace gouge::theory::io
