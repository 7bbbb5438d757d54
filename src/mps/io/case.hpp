#pragma once
/// A case as the solver sees it: typed settings in SI units and the particles of its geometry. Only io turns
/// text into these structs.
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mps/cases/geometry.hpp"
#include "mps/core/error.hpp"
#include "mps/time/run_settings.hpp"

namespace mps {

struct OutputSettings {
  bool snapshots = true;  ///< write particles_NNNNNN.vtu and particles.pvd
  bool plot = true;       ///< draw sensors.png, the quick look of the sensors, at the end of the run
};

/// Names of the pressure scheme parts, for messages and the summary.
struct SchemeName {
  std::string scheme;  ///< e.g. "P-PND-DF-HG", or "custom" when the parts match none of the six
};

/// What a wave maker of the case makes by linear theory (docs/method.md section 7), for `mps check` and the
/// summary.
struct WaveMakerFacts {
  std::string wall;          ///< the wall's label
  std::string motion;        ///< "piston" or "flap"
  std::string law;           ///< "sine", "wave" or "series"
  Real period = 0;           ///< [s] (sine and wave)
  Real depth = 0;            ///< still-water depth at the wave maker [m]
  Real hinge_height = 0;     ///< of a flap's hinge above the floor [m]
  Real stroke = 0;           ///< S: twice the amplitude of the displacement at the still-water level [m]
  Real angle_amplitude = 0;  ///< a flap's [rad]
  Real kh = 0, wavelength = 0, group_velocity = 0;
  Real height = 0;                 ///< the wave height linear theory expects [m]
  std::string first_move;          ///< "into the water" or "away from the water" (its first motion)
  bool absorption = false;         ///< the paddle absorbs the waves that come back to it
  Real absorption_gauge = 0;       ///< how far in front of the paddle it reads the elevation [m]
  Real absorption_near_field = 0;  ///< the near field's amplitude there over the progressive wave's [-]
};

/// What `mps check` says of a floating body.
struct BodyFacts {
  std::string body;  ///< its label
  Real area = 0;     ///< of its outline [m^2]
  Real mass = 0;     ///< [kg/m]
  Real density = 0;  ///< mass / area [kg/m^3]
  Real inertia = 0;  ///< about the centre of mass [kg m^2/m]
  Vec<2> centre = Vec<2>::Zero();
  Index particles = 0;
  bool sinks = false;     ///< denser than the fluid
  Real draft = 0;         ///< Archimedes: depth of its lowest point below the water line in still water [m]
  Real water_level = 0;   ///< the still-water level the draft is measured from (the highest fluid block) [m]
  Real start_offset = 0;  ///< how far above its floating position it starts [m] (negative: below)
};

/// What `mps check` and summary.json say of a sensor: where it reads and what.
struct SensorFacts {
  std::string name;
  std::string unit;           ///< as sensors.csv's header states it
  std::string place;          ///< in words: its region, wall and face, or body
  Index fluid_at_start = -1;  ///< fluid particles in its region at t = 0 (-1: it reads no region)
  bool read_nothing = false;  ///< it read 0 or nan at every sample of the run (set at its end)
};

/// A file the case reads (a motion's series), copied into the run folder so that its case.toml repeats the
/// run.
struct InputFile {
  std::filesystem::path source;
  std::string name;  ///< its name in the run folder
};

/// A case of dimension Dim (2 or 3, `case.dimension`; the vertical axis is the last: y in 2D, z in 3D).
template <int Dim>
struct Case {
  static constexpr int dimension = Dim;
  std::string name;
  std::string description;
  std::filesystem::path source;  ///< the case file
  std::string scheme;            ///< the paper's name of the pressure scheme in force
  Geometry<Dim> geometry;
  RunSettings<Dim> run;
  OutputSettings output;
  ParticleSet<Dim> particles;  ///< built from the geometry
  std::vector<WaveMakerFacts> wave_makers;
  std::vector<BodyFacts> bodies;
  std::vector<SensorFacts> sensors;
  std::vector<InputProblem> warnings;  ///< what may be a mistake but need not be, each with its key
  std::vector<InputProblem> notes;     ///< what a user should know (a sensor dry at the start), with its key
  std::vector<InputFile> inputs;
  std::string resolved_toml;  ///< the case with every default filled in and every override applied
  std::string resolved_json;  ///< the same, as JSON
};

/// The peak memory [B] of a run of `particles` particles, from measured runs (docs/performance.md): some 8 MB
/// of the process, then 880 B a particle in 2D (a 102 239-particle tank) and 1 750 B in 3D (the 20
/// 208-particle still_water_3d case: 43 MB at its peak), the 3D neighbour lists being some five times longer.
constexpr double estimated_memory_bytes(int dimension, double particles) {
  return 8e6 + particles * (dimension == 3 ? 1750.0 : 880.0);
}

/// A case of either dimension, as its file chose (`case.dimension`); app/ picks the instantiation once, by
/// visiting it.
using AnyCase = std::variant<Case<2>, Case<3>>;

/// Reads, overrides ("dotted.key=value") and validates a case, and builds its particles. Throws InputError
/// with every problem found, each naming its key; nothing is written.
AnyCase load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides);

/// The same for the text of a case file; `file` names it in messages, and the files it reads (a motion's
/// series) are found relative to its folder.
AnyCase load_case_text(std::string_view text, const std::filesystem::path& file,
                       const std::vector<std::string>& overrides);

}  // namespace mps
