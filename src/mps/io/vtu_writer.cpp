#include "mps/io/vtu_writer.hpp"

#include <cstdint>
#include <cstring>

#include <fmt/format.h>

#include "mps/io/atomic_file.hpp"

namespace mps {

namespace {

/// Collects the XML header and the raw appended data blocks (each preceded by its UInt64 byte count).
class AppendedData {
 public:
  template <class T>
  void array(std::string& xml, std::string_view type, std::string_view name, int components,
             const std::vector<T>& v) {
    xml += fmt::format(
        R"(        <DataArray type="{}" Name="{}" NumberOfComponents="{}" format="appended" offset="{}"/>)"
        "\n",
        type, name, components, data_.size());
    const std::uint64_t bytes = v.size() * sizeof(T);
    append(&bytes, sizeof bytes);
    append(v.data(), bytes);
  }
  const std::string& bytes() const { return data_; }

 private:
  void append(const void* p, std::size_t n) { data_.append(static_cast<const char*>(p), n); }
  std::string data_;
};

}  // namespace

template <int Dim>
void write_vtu(const std::filesystem::path& path, const ParticleSet<Dim>& p) {
  const Index n = p.n_active();
  std::vector<double> points(3 * static_cast<std::size_t>(n), 0.0),
      velocity(3 * static_cast<std::size_t>(n), 0.0);
  std::vector<double> pressure(n), density(n);
  std::vector<std::uint8_t> kind(n), surface(n), cell_types(n, 1);  // 1 = VTK_VERTEX
  std::vector<std::uint32_t> id(n);
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (Index i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) {
      points[3 * i + d] = p.position[i][d];
      velocity[3 * i + d] = p.velocity[i][d];
    }
    pressure[i] = p.pressure[i];
    density[i] = p.number_density[i];
    kind[i] = static_cast<std::uint8_t>(p.kind[i]);
    surface[i] = p.free_surface[i];
    id[i] = p.id[i];
    connectivity[i] = i;
    offsets[i] = i + 1;
  }
  AppendedData data;
  std::string xml;
  xml += R"(<?xml version="1.0"?>)"
         "\n"
         R"(<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">)"
         "\n  <UnstructuredGrid>\n";
  xml += fmt::format(R"(    <Piece NumberOfPoints="{}" NumberOfCells="{}">)"
                     "\n",
                     n, n);
  xml += "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  data.array(xml, "Float64", "pressure", 1, pressure);
  data.array(xml, "Float64", "velocity", 3, velocity);
  data.array(xml, "UInt8", "kind", 1, kind);
  data.array(xml, "UInt8", "free_surface", 1, surface);
  data.array(xml, "Float64", "number_density", 1, density);
  data.array(xml, "UInt32", "id", 1, id);
  xml += "      </PointData>\n      <Points>\n";
  data.array(xml, "Float64", "Points", 3, points);
  xml += "      </Points>\n      <Cells>\n";
  data.array(xml, "Int64", "connectivity", 1, connectivity);
  data.array(xml, "Int64", "offsets", 1, offsets);
  data.array(xml, "UInt8", "types", 1, cell_types);
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";
  xml += data.bytes();
  xml += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomically(path, xml);
}

void PvdCollection::add(double time, const std::string& file_name) {
  entries_.emplace_back(time, file_name);
  write();
}

void PvdCollection::reset(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  write();
}

void PvdCollection::write() const {
  std::string xml = R"(<?xml version="1.0"?>)"
                    "\n"
                    R"(<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">)"
                    "\n  <Collection>\n";
  for (const auto& [t, f] : entries_)
    xml += fmt::format(R"(    <DataSet timestep="{:.9g}" group="" part="0" file="{}"/>)"
                       "\n",
                       t, f);
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path_, xml);
}

template void write_vtu<2>(const std::filesystem::path&, const ParticleSet<2>&);
template void write_vtu<3>(const std::filesystem::path&, const ParticleSet<3>&);

}  // namespace mps
