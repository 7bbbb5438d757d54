#pragma once
/// ParaView-ready particle snapshots: VTK XML unstructured grids (raw appended binary) and the PVD time
/// series.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mps/core/particle_set.hpp"

namespace mps {

/// Writes the active particles of `p` as a .vtu file: points (3 components, z = 0 in 2D), one vertex cell per
/// particle, and the point data pressure [Pa], velocity [m/s, 3 components], kind, free_surface,
/// number_density and id.
template <int Dim>
void write_vtu(const std::filesystem::path& path, const ParticleSet<Dim>& p);

/// The .pvd collection that lists the snapshots with their times; rewritten (atomically) at every snapshot so
/// that it is always readable.
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}
  void add(double time, const std::string& file_name);
  /// Starts again from these entries (a resumed run: those of its checkpoint).
  void reset(std::vector<std::pair<double, std::string>> entries);
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }

 private:
  void write() const;
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace mps
