// Fuzz target: the HDF5 run-file reader of fits (fits/io/sweep_reader.cpp, read_run).
// Input: the bytes of a file. They are written to an anonymous in-memory file (memfd) that
// read_run opens by its /proc/self/fd path, so the reader runs exactly as on a real file.
// Allowed outcomes: a RunRecord, or gouge::IoError naming the file. Anything else thrown, a
// crash, a hang or a leak is a finding. A record that is returned must hold what the reader
// promises: /summary/I, the three scene keys, and consistent P(x) sizes.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_check.hpp"
#include "gouge/fits/sweep.hpp"
#include "gouge/support/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool no_locking = [] { return ::setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1) == 0; }();
  FUZZ_CHECK(no_locking);
  const int fd = ::memfd_create("run.h5", 0);
  FUZZ_CHECK(fd >= 0);
  for (std::size_t done = 0; done < size;) {
    const ssize_t w = ::write(fd, data + done, size - done);
    FUZZ_CHECK(w > 0);
    done += static_cast<std::size_t>(w);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    const gouge::fits::RunRecord rec = gouge::fits::read_run(path);
    FUZZ_CHECK(rec.has("I"));
    FUZZ_CHECK(rec.numbers.count("contact.delta") && rec.numbers.count("contact.mu_p") &&
               rec.numbers.count("particles.n"));
    if (rec.pdf) {
      FUZZ_CHECK(rec.pdf->edges.size() == rec.pdf->density.size() + 1);
      FUZZ_CHECK(rec.pdf->counts.size() == rec.pdf->density.size());
    }
  } catch (const gouge::IoError&) {
  }
  ::close(fd);
  return 0;
}
