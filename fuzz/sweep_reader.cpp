// Fuzz target: the HDF5 run-file reader of fits (fits/io/sweep_reader.cpp, read_run).
// Input: the bytes of a file, written to a temporary file (one per process, rewritten for
// each input) that read_run opens as it opens a real run file. (An anonymous memfd cannot
// stand in: HDF5 resolves the path with realpath(), which fails on /proc/self/fd links.)
// Allowed outcomes: a RunRecord, or gouge::IoError naming the file. Anything else thrown, a
// crash, a hang or a leak is a finding. A record that is returned must hold what the reader
// promises: /summary/I, the three scene keys, and consistent P(x) sizes.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_check.hpp"
#include "gouge/fits/sweep.hpp"
#include "gouge/support/error.hpp"

// Inputs read_run accepted; the replay checks the seeds are among them (a reader that refuses
// every file would pass any corpus otherwise).
long fuzz_accepted_inputs = 0;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path = [] {
    ::setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
    return std::filesystem::temp_directory_path() / ("gouge-fuzz-run-" + std::to_string(::getpid()) + ".h5");
  }();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    FUZZ_CHECK(out.good());
  }
  try {
    const gouge::fits::RunRecord rec = gouge::fits::read_run(path);
    FUZZ_CHECK(rec.has("I"));
    FUZZ_CHECK(rec.numbers.count("contact.delta") && rec.numbers.count("contact.mu_p") &&
               rec.numbers.count("particles.n"));
    if (rec.pdf) {
      FUZZ_CHECK(rec.pdf->edges.size() == rec.pdf->density.size() + 1);
      FUZZ_CHECK(rec.pdf->counts.size() == rec.pdf->density.size());
    }
    ++fuzz_accepted_inputs;
  } catch (const gouge::IoError&) {
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return 0;
}
