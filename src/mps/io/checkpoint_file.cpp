#include "mps/io/checkpoint_file.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "mps/io/atomic_file.hpp"

namespace mps {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagic = "MPS checkpoint\n";
constexpr std::uint32_t kVersion = 1;
constexpr const char* kNewest = "checkpoint.mps";
constexpr const char* kPrevious = "checkpoint.previous.mps";
constexpr const char* kNext =
    "checkpoint.next.mps";  ///< a new one, whole on disk before it replaces the newest

std::string hex(std::uint64_t h) {
  return fmt::format("{:016x}", h);
}

bool read_file(const fs::path& path, std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

std::uint64_t fingerprint(std::string_view bytes, std::uint64_t h) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::string executable_fingerprint() {
  std::string bytes;
  if (!read_file("/proc/self/exe", bytes) || bytes.empty()) return "unknown";
  return hex(fingerprint(bytes));
}

std::string files_fingerprint(const std::vector<fs::path>& files) {
  std::uint64_t h = fingerprint("");
  for (const auto& f : files) {
    std::string bytes;
    read_file(f, bytes);
    h = fingerprint(f.filename().string(), h);
    h = fingerprint(std::to_string(bytes.size()), h);
    h = fingerprint(bytes, h);
  }
  return hex(h);
}

template <int Dim>
std::uint64_t particles_fingerprint(const ParticleSet<Dim>& p) {
  std::uint64_t h = fingerprint("");
  const auto add = [&](const auto& values) {
    h = fingerprint(
        std::string_view(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(values[0])), h);
  };
  add(p.position);
  add(p.kind);
  add(p.group);
  return h;
}
template std::uint64_t particles_fingerprint<2>(const ParticleSet<2>&);
template std::uint64_t particles_fingerprint<3>(const ParticleSet<3>&);

std::string encode_checkpoint(const Checkpoint& c) {
  StateWriter w;
  w.put_string(c.identity.build);
  w.put_string(c.identity.commit);
  w.put_string(c.identity.case_fingerprint);
  w.put(c.identity.particles_fingerprint);
  w.put(c.step), w.put(c.time);
  w.put(c.outputs.sensors_bytes), w.put(c.outputs.solver_bytes);
  w.put<std::uint64_t>(c.outputs.snapshots.size());
  for (const auto& [t, name] : c.outputs.snapshots) w.put(t), w.put_string(name);
  w.put_string(c.state);
  std::string bytes(kMagic);
  bytes.append(reinterpret_cast<const char*>(&kVersion), sizeof kVersion);
  bytes += w.bytes();
  const std::uint64_t sum = fingerprint(bytes);
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return bytes;
}

Checkpoint decode_checkpoint(std::string_view bytes) {
  if (bytes.substr(0, kMagic.size()) != kMagic) throw StateError("not a checkpoint of mps");
  if (bytes.size() < kMagic.size() + sizeof(std::uint32_t) + sizeof(std::uint64_t))
    throw StateError("cut short");
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
  const std::string_view body = bytes.substr(0, bytes.size() - sizeof sum);
  if (fingerprint(body) != sum) throw StateError("damaged or cut short (its checksum does not match)");
  std::uint32_t version = 0;
  std::memcpy(&version, body.data() + kMagic.size(), sizeof version);
  if (version != kVersion)
    throw StateError(fmt::format("written in format {}; this build reads format {}", version, kVersion));
  StateReader r(body.substr(kMagic.size() + sizeof version));
  Checkpoint c;
  c.identity.build = r.get_string();
  c.identity.commit = r.get_string();
  c.identity.case_fingerprint = r.get_string();
  r.get(c.identity.particles_fingerprint);
  r.get(c.step), r.get(c.time);
  r.get(c.outputs.sensors_bytes), r.get(c.outputs.solver_bytes);
  const auto n = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    const auto t = r.get<double>();
    c.outputs.snapshots.emplace_back(t, r.get_string());
  }
  c.state = r.get_string();
  if (!r.done()) throw StateError("damaged (bytes left over)");
  return c;
}

void write_checkpoint(const fs::path& folder, const Checkpoint& c) {
  const fs::path newest = folder / kNewest, previous = folder / kPrevious;
  const fs::path next = folder / kNext;
  write_file_atomically(next, encode_checkpoint(c), true);  // whole on disk before anything is replaced
  // the newest becomes the previous through a hard link, so that checkpoint.mps exists at every moment (a
  // kill between the two renames of a plain rotation left only checkpoint.previous.mps)
  std::error_code error;
  if (fs::exists(newest)) {
    const fs::path link = folder / (std::string(kPrevious) + ".tmp");
    fs::remove(link, error);
    fs::create_hard_link(newest, link, error);
    if (!error)
      fs::rename(link, previous, error);
    else
      fs::copy_file(newest, previous, fs::copy_options::overwrite_existing, error);  // no hard links here
  }
  fs::rename(next, newest);
}

FoundCheckpoint read_newest_checkpoint(const fs::path& folder) {
  FoundCheckpoint best;
  bool found = false;
  // the newer of the two whole ones (by step): after a cut between the two renames of write_checkpoint,
  // checkpoint.next.mps may be the newest whole one
  for (const char* name : {kNewest, kPrevious, kNext}) {
    const fs::path file = folder / name;
    if (!fs::exists(file)) continue;
    std::string bytes;
    if (!read_file(file, bytes)) {
      best.passed_over.push_back(fmt::format("{}: cannot be read", name));
      continue;
    }
    try {
      Checkpoint c = decode_checkpoint(bytes);
      if (!found || c.step > best.checkpoint.step) {
        best.checkpoint = std::move(c);
        best.file = file;
        found = true;
      }
    } catch (const StateError& e) {
      best.passed_over.push_back(fmt::format("{}: {}", name, e.what()));
    }
  }
  if (!found) {
    std::string why = best.passed_over.empty()
                          ? std::string("there is no checkpoint.mps (a completed run keeps none)")
                          : "";
    for (const auto& p : best.passed_over) why += (why.empty() ? "" : "; ") + p;
    throw StateError(fmt::format("no checkpoint to resume from in {}: {}", folder.string(), why));
  }
  return best;
}

void remove_checkpoints(const fs::path& folder) {
  std::error_code ignored;
  for (const char* name : {kNewest, kPrevious, kNext}) {
    fs::remove(folder / name, ignored);
    fs::remove(folder / (std::string(name) + ".tmp"), ignored);
  }
}

bool is_checkpoint_file(std::string_view name) {
  return name.starts_with("checkpoint.") && (name.ends_with(".mps") || name.ends_with(".mps.tmp"));
}

}  // namespace mps
