// Helpers shared by the cam tests: schedules, temporary files, running external readers.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "cyclo/rotor/kinematics.h"
#include "cyclo/rotor/model.h"

namespace cyclo::camgen::testing {

inline rotor::EccentricLinkage rig() { return rotor::EccentricLinkage(rotor::RotorGeometry{}); }

/// The rig's eccentric schedule at a nominal amplitude, plus optional harmonics.
inline rotor::PitchSchedule schedule(double amplitude_deg, std::vector<rotor::HarmonicInput> h = {},
                                     double rotation_deg = 0.0) {
  const auto lk = rig();
  return rotor::PitchSchedule(lk, lk.eccentricity_for_peak(amplitude_deg * rotor::kRadPerDeg),
                              rotation_deg * rotor::kRadPerDeg, std::move(h));
}

/// An HHC schedule like the ones the optimiser returns: 3/rev and 5/rev inputs of a few degrees.
inline std::vector<rotor::HarmonicInput> hhc_inputs() {
  return {rotor::harmonic_from_polar(3, 2.0 * rotor::kRadPerDeg, 10.0 * rotor::kRadPerDeg),
          rotor::harmonic_from_polar(5, 1.0 * rotor::kRadPerDeg, 40.0 * rotor::kRadPerDeg)};
}

/// A fresh directory under the system temporary directory, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "cyclo-cam-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

 private:
  std::filesystem::path path_;
};

struct Run {
  int status = -1;
  std::string out;
};

/// Runs a shell command and captures its standard output (standard error is merged when asked).
inline Run run(const std::string& cmd) {
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::string env(const char* name, const char* fallback = "") {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

}  // namespace cyclo::camgen::testing
