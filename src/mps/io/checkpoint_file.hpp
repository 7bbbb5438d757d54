#pragma once
/// Checkpoint files of a run folder: `checkpoint.mps` (the newest) and `checkpoint.previous.mps` (the one
/// before), each written whole or not at all and closed by a checksum, so that a torn or damaged file is
/// seen and the other one used.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mps/core/particle_set.hpp"
#include "mps/core/state_archive.hpp"

namespace mps {

/// What says whether a checkpoint can go on in this program and this run folder.
struct CheckpointIdentity {
  std::string build;   ///< fingerprint of the executable that wrote it (the same bits need the same code)
  std::string commit;  ///< its git commit, for the messages
  std::string case_fingerprint;             ///< of the run folder's case.toml and the series it reads
  std::uint64_t particles_fingerprint = 0;  ///< of the particles as the case builds them
};

/// Where the run folder's appended outputs stood at the checkpoint.
struct OutputMarks {
  std::uint64_t sensors_bytes = 0;                        ///< length of sensors.csv
  std::uint64_t solver_bytes = 0;                         ///< length of solver.csv
  std::vector<std::pair<double, std::string>> snapshots;  ///< particles.pvd's entries (time, file)
};

struct Checkpoint {
  CheckpointIdentity identity;
  std::int64_t step = 0;  ///< the last step done
  double time = 0;        ///< its end [s]
  OutputMarks outputs;
  std::string state;  ///< the simulation's (run_simulation's `resume`)
};

/// The file's bytes: a magic line, the format version, the checkpoint, and a checksum of it all.
std::string encode_checkpoint(const Checkpoint& c);
/// Throws StateError when the bytes are not a whole checkpoint of this format.
Checkpoint decode_checkpoint(std::string_view bytes);

/// Writes c as the folder's newest checkpoint (durably; the one it replaces becomes the previous one, and the
/// one before that is removed). Throws std::runtime_error when it cannot be written (a full disk): the
/// checkpoints already there are then kept as they were.
void write_checkpoint(const std::filesystem::path& folder, const Checkpoint& c);

/// The newest whole checkpoint of the folder, and why any other was passed over.
struct FoundCheckpoint {
  Checkpoint checkpoint;
  std::filesystem::path file;
  std::vector<std::string> passed_over;  ///< "file: reason"
};
/// Throws StateError, with the reason for each file, when the folder holds none that is whole.
FoundCheckpoint read_newest_checkpoint(const std::filesystem::path& folder);

/// Removes the folder's checkpoints (a completed run needs none).
void remove_checkpoints(const std::filesystem::path& folder);

/// The names of the checkpoint files (for clearing a run folder).
bool is_checkpoint_file(std::string_view name);

/// 64-bit FNV-1a of bytes, continuing from `h`.
std::uint64_t fingerprint(std::string_view bytes, std::uint64_t h = 1469598103934665603ULL);
/// Of this program's executable (/proc/self/exe), as hex; "unknown" where it cannot be read.
std::string executable_fingerprint();
/// Of the contents of the files, in order, as hex; a missing file counts as empty.
std::string files_fingerprint(const std::vector<std::filesystem::path>& files);
/// Of the particles' positions, kinds and groups as a case builds them.
template <int Dim>
std::uint64_t particles_fingerprint(const ParticleSet<Dim>& p);

}  // namespace mps
